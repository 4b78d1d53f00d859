// Composition of one self-contained MJCF document from the robot file and a terrain.
// The run directory's scene.xml must load with no other file beside it, so the
// robot's mesh files are read with Assimp and written inline as
// <mesh name=".." vertex=".." face=".."/>; the terrain's asset and worldbody XML
// fragments are appended; the robot's standalone geom `floor` is dropped unless asked
// to keep it. Same inputs give the same bytes.
#pragma once

#include <string>

namespace stonewalk {

// Name of the robot file's standalone ground geom, removed when keep_floor is false.
inline constexpr const char* kFloorGeomName = "floor";

// robot_xml_path: an MJCF whose <mesh file=...> paths resolve through its
// <compiler meshdir> relative to the file. extra_assets / extra_worldbody: zero or more
// XML elements each (e.g. `<geom name="stone_0" type="box" .../>`), appended to <asset>
// and <worldbody>. Throws InputError naming the file or fragment that does not parse,
// or a mesh that cannot be read.
std::string ComposeSceneXml(const std::string& robot_xml_path, const std::string& extra_assets,
                            const std::string& extra_worldbody, bool keep_floor);

}  // namespace stonewalk
