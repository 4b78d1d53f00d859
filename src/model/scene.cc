#include "model/scene.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <tinyxml2.h>

#include <assimp/Importer.hpp>
#include <cstdio>
#include <cstring>
#include <string>

#include "core/error.h"

namespace stonewalk {
namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

std::string JoinPath(const std::string& directory, const std::string& file) {
  if (!file.empty() && file[0] == '/') return file;
  return directory + "/" + file;
}

// Appends `value` with 9 significant digits (float round trip) and a separator.
void AppendNumber(std::string* out, double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.9g ", value);
  out->append(buffer);
}

// Reads a mesh file and writes its merged, indexed triangles into `mesh` as MuJoCo's
// inline vertex/face attributes (replacing `file`).
void InlineMesh(const std::string& path, XMLElement* mesh) {
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mNumMeshes == 0) {
    throw InputError(path, 0, "mesh", std::string("cannot read: ") + importer.GetErrorString());
  }
  std::string vertices;
  std::string faces;
  unsigned int offset = 0;
  for (unsigned int m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    for (unsigned int v = 0; v < part->mNumVertices; ++v) {
      AppendNumber(&vertices, part->mVertices[v].x);
      AppendNumber(&vertices, part->mVertices[v].y);
      AppendNumber(&vertices, part->mVertices[v].z);
    }
    for (unsigned int f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines are not part of a shell
      for (int k = 0; k < 3; ++k) faces += std::to_string(face.mIndices[k] + offset) + " ";
    }
    offset += part->mNumVertices;
  }
  if (!vertices.empty()) vertices.pop_back();
  if (!faces.empty()) faces.pop_back();
  mesh->DeleteAttribute("file");
  mesh->SetAttribute("vertex", vertices.c_str());
  mesh->SetAttribute("face", faces.c_str());
}

XMLElement* ChildOrNew(XMLElement* parent, const char* name) {
  XMLElement* child = parent->FirstChildElement(name);
  return child != nullptr ? child : parent->InsertNewChildElement(name);
}

// Parses `fragment` (a sequence of elements) and appends deep copies to `parent`.
void AppendFragment(const std::string& fragment, const char* what, XMLDocument* document,
                    XMLElement* parent) {
  if (fragment.empty()) return;
  XMLDocument parsed;
  const std::string wrapped = "<fragment>" + fragment + "</fragment>";
  if (parsed.Parse(wrapped.c_str(), wrapped.size()) != tinyxml2::XML_SUCCESS) {
    throw InputError(what, parsed.ErrorLineNum(), "xml", parsed.ErrorStr());
  }
  for (const XMLNode* node = parsed.RootElement()->FirstChild(); node != nullptr;
       node = node->NextSibling()) {
    parent->InsertEndChild(node->DeepClone(document));
  }
}

void RemoveNamedGeoms(XMLElement* parent, const char* name) {
  XMLElement* child = parent->FirstChildElement("geom");
  while (child != nullptr) {
    XMLElement* next = child->NextSiblingElement("geom");
    const char* child_name = child->Attribute("name");
    if (child_name != nullptr && std::strcmp(child_name, name) == 0) parent->DeleteChild(child);
    child = next;
  }
}

}  // namespace

std::string ComposeSceneXml(const std::string& robot_xml_path, const std::string& extra_assets,
                            const std::string& extra_worldbody, bool keep_floor) {
  XMLDocument document;
  if (document.LoadFile(robot_xml_path.c_str()) != tinyxml2::XML_SUCCESS) {
    throw InputError(robot_xml_path, document.ErrorLineNum(), "xml", document.ErrorStr());
  }
  XMLElement* root = document.RootElement();
  if (root == nullptr || std::strcmp(root->Name(), "mujoco") != 0) {
    throw InputError(robot_xml_path, 0, "mujoco", "the root element is not <mujoco>");
  }

  // Mesh files resolve through <compiler meshdir>, which the inline scene no longer needs.
  std::string mesh_directory = DirectoryOf(robot_xml_path);
  if (XMLElement* compiler = root->FirstChildElement("compiler")) {
    if (const char* meshdir = compiler->Attribute("meshdir")) {
      mesh_directory = JoinPath(mesh_directory, meshdir);
      compiler->DeleteAttribute("meshdir");
    }
  }
  XMLElement* asset = ChildOrNew(root, "asset");
  for (XMLElement* mesh = asset->FirstChildElement("mesh"); mesh != nullptr;
       mesh = mesh->NextSiblingElement("mesh")) {
    if (const char* file = mesh->Attribute("file"))
      InlineMesh(JoinPath(mesh_directory, file), mesh);
  }
  AppendFragment(extra_assets, "<extra_assets>", &document, asset);

  XMLElement* worldbody = ChildOrNew(root, "worldbody");
  if (!keep_floor) RemoveNamedGeoms(worldbody, kFloorGeomName);
  AppendFragment(extra_worldbody, "<extra_worldbody>", &document, worldbody);

  tinyxml2::XMLPrinter printer;
  document.Print(&printer);
  return std::string(printer.CStr(), static_cast<size_t>(printer.CStrSize() - 1));
}

}  // namespace stonewalk
