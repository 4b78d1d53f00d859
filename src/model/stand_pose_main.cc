// durus_stand_pose [MODEL.xml]: solves the `stand` keyframe and prints it as an MJCF <key>.
#include <cstdio>
#include <exception>
#include <string>

#include "model/model.h"
#include "model/stand_pose.h"

int main(int argc, char** argv) {
  try {
    const std::string path = argc > 1 ? argv[1] : stonewalk::DefaultModelPath();
    const stonewalk::ModelPtr model = stonewalk::LoadModel(path);
    const Eigen::VectorXd qpos = stonewalk::SolveStandPose(model.get());
    std::printf("<key name=\"stand\" qpos=\"");
    for (int i = 0; i < qpos.size(); ++i) std::printf(i ? " %.6f" : "%.6f", qpos[i]);
    std::printf("\"/>\n");
    std::printf("<!-- static spring compression %.6f m -->\n",
                stonewalk::StaticSpringCompression(model.get()));
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return 2;
  }
  return 0;
}
