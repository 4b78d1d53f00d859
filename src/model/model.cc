#include "model/model.h"

#include <cstring>

#include "core/error.h"

namespace stonewalk {
namespace {

constexpr int kErrorSize = 1024;

}  // namespace

ModelPtr LoadModel(const std::string& xml_path) {
  char error[kErrorSize] = "";
  ModelPtr model(mj_loadXML(xml_path.c_str(), nullptr, error, kErrorSize));
  if (!model) throw InputError(xml_path, 0, "mjcf", error);
  return model;
}

ModelPtr LoadModelFromString(const std::string& xml) {
  // mjVFS is ~2 MB (fixed tables), so it lives on the heap; mj_deleteVFS frees its files.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* kName = "stonewalk_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0) {
    throw InputError("<string>", 0, "mjcf", "cannot allocate the in-memory file");
  }
  const int index = mj_findFileVFS(vfs.get(), kName);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[kErrorSize] = "";
  ModelPtr model(mj_loadXML(kName, vfs.get(), error, kErrorSize));
  mj_deleteVFS(vfs.get());
  if (!model) throw InputError("<string>", 0, "mjcf", error);
  return model;
}

DataPtr MakeData(const mjModel* model) { return DataPtr(mj_makeData(model)); }

std::string DefaultModelPath() { return STONEWALK_SOURCE_DIR "/models/durus/durus.xml"; }

void ResetToKeyframe(const mjModel* model, mjData* data, const std::string& name) {
  const int key = mj_name2id(model, mjOBJ_KEY, name.c_str());
  if (key < 0) throw InputError("", 0, name, "the model has no such keyframe");
  mj_resetDataKeyframe(model, data, key);
  mj_forward(model, data);
}

}  // namespace stonewalk
