// Loading the DURUS-like MJCF into MuJoCo with RAII ownership. Every other module
// gets its mjModel/mjData through these helpers, so a bad file always surfaces as a
// stonewalk::InputError carrying MuJoCo's own compiler message.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace stonewalk {

struct ModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct DataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Compiles an MJCF file (mesh paths relative to it). Throws InputError(xml_path, 0,
// "mjcf", <MuJoCo's error>) when the file is missing or does not compile.
ModelPtr LoadModel(const std::string& xml_path);

// Compiles an MJCF document held in memory; it must reference no other file (use
// ComposeSceneXml for a self-contained one). Throws InputError("<string>", ...).
ModelPtr LoadModelFromString(const std::string& xml);

// mj_makeData wrapped in a DataPtr.
DataPtr MakeData(const mjModel* model);

// models/durus/durus.xml in the source tree.
std::string DefaultModelPath();

// Copies keyframe `name` (qpos, qvel, act, ctrl, time) into data and runs mj_forward.
// Throws InputError if the model has no such keyframe.
void ResetToKeyframe(const mjModel* model, mjData* data, const std::string& name);

}  // namespace stonewalk
