// durus_meshes OUT_DIR: writes the robot's procedural link shells as OUT_DIR/<link>.stl.
#include <iostream>

#include "model/mesh_generator.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: durus_meshes OUT_DIR\n";
    return 2;
  }
  try {
    for (const stonewalk::LinkMesh& link : stonewalk::DurusLinkMeshes()) {
      const std::string path = std::string(argv[1]) + "/" + link.name + ".stl";
      stonewalk::WriteBinaryStl(link.mesh, path);
      std::cout << path << ": " << link.mesh.faces.size() << " triangles\n";
    }
  } catch (const std::exception& error) {
    std::cerr << error.what() << "\n";
    return 3;
  }
  return 0;
}
