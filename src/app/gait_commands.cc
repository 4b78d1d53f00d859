// `stonewalk gait optimize [--config FILE] --out FILE.json`: the HZD gait optimisation
// (docs/method.md §4, src/gait/). Progress goes to stderr. Exit 0 and the gait file written
// (through a temporary file renamed into place) when IPOPT reports Solve_Succeeded;
// exit 1 with IPOPT's status (or the wall-time limit it hit) on stderr, and nothing
// written, when it does not converge; exit 2 for a bad config or --out.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "app/command_registry.h"
#include "app/commands.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/json_file.h"
#include "gait/gait_library.h"
#include "gait/gait_optimizer.h"
#include "gait_files/gait_library.h"

namespace stonewalk {
namespace {

struct GaitOptimizeOptions {
  std::string config;
  std::string out;
};

int GaitOptimizeCommand(const GaitOptimizeOptions& options) {
  const gait::GaitConfig config =
      options.config.empty() ? gait::GaitConfig{} : gait::LoadGaitConfig(options.config);
  const std::filesystem::path out(options.out);
  const std::filesystem::path parent = out.has_parent_path() ? out.parent_path() : ".";
  if (!std::filesystem::is_directory(parent)) {
    throw InputError("<command line>", 0, "--out",
                     "directory " + parent.string() + " does not exist");
  }
  const int every = config.solver.print_every;
  const gait::GaitResult result =
      gait::OptimizeGait(config, [every](const gait::IterationInfo& info) {
        if (info.iteration % every == 0) {
          std::fprintf(stderr,
                       "gait: iter %5d  objective %.6e  infeasibility %.3e  dual %.3e  %.1f s\n",
                       info.iteration, info.objective, info.infeasibility, info.dual_infeasibility,
                       info.elapsed);
        }
        return !InterruptRequested();  // SIGINT/SIGTERM stop IPOPT at this iteration
      });
  ThrowIfInterrupted();
  std::fprintf(stderr,
               "gait: %s after %d iterations, constraint violation %.3e (worst: %s), objective "
               "%.6f, %.1f s\n",
               result.status.c_str(), result.iterations, result.constraint_violation,
               result.worst_constraint.c_str(), result.objective, result.wall_time);
  if (result.wall_time_exceeded) {
    std::fprintf(
        stderr,
        "stonewalk: gait optimisation stopped at the wall-time limit solver.max_wall_time = %g s "
        "after %d iterations (%.1f s); %s not written\n",
        config.solver.max_wall_time, result.iterations, result.wall_time, options.out.c_str());
    return 1;
  }
  if (!result.converged) {
    std::fprintf(stderr,
                 "stonewalk: gait optimisation did not converge (IPOPT status %s, code %d); %s not "
                 "written\n",
                 result.status.c_str(), result.status_code, options.out.c_str());
    return 1;
  }
  const std::string staging = options.out + ".partial-" + std::to_string(getpid());
  WriteJson(staging, result.gait);
  std::filesystem::rename(staging, out);
  const auto& achieved = result.gait["achieved"];
  std::printf(
      "gait: step length %.4f m, width %.4f m, speed %.4f m/s, cost of transport %.4f -> %s\n",
      achieved["step_length"].get<double>(), achieved["step_width"].get<double>(),
      achieved["speed"].get<double>(), achieved["cost_of_transport"].get<double>(),
      options.out.c_str());
  return 0;
}

struct GaitLibraryOptions {
  std::string config;
  std::string out;
  int jobs = 2;  // solves at a time (each with the config's solver.threads)
};

std::string NodeKey(double length, double width) {
  char key[64];
  std::snprintf(key, sizeof key, "%.4f x %.4f", length, width);
  return key;
}

// The library file: the accepted gaits in continuation order and the grid nodes left out.
nlohmann::json LibraryJson(const gait::GaitLibraryConfig& config, const nlohmann::json& gaits,
                           const nlohmann::json& rejected, double wall_time) {
  GaitLibraryBuild build;
  build.vd = config.gait.target.speed;
  build.step_lengths = config.step_lengths;
  build.step_widths = config.step_widths;
  build.wall_time_s = wall_time;
  build.max_torso_lean = config.max_torso_lean;
  build.max_violation = config.max_violation;
  build.continuation = config.continuation;
  build.warm_start_barrier = config.warm_start_barrier;
  return GaitLibraryJson(build, gaits, rejected);
}

void WriteAtomically(const std::string& path, const nlohmann::json& value) {
  const std::string staging = path + ".partial-" + std::to_string(getpid());
  WriteJson(staging, value);
  std::filesystem::rename(staging, path);
}

// Builds the library with `jobs` solves at a time, in continuation order: a grid node
// starts once a grid neighbour has converged, from that neighbour's primal-dual solution
// (from the walking pattern only for the first node, or when every neighbour was left
// out). The file is rewritten after each gait, so an interrupt keeps the finished gaits.
// The solutions (x and multipliers, for warm starts) go to a sidecar OUT.solutions.json; a
// rerun keeps every gait of OUT whose settings are this config's and warm-starts from the
// sidecar where it has the neighbour.
class LibraryBuild {
 public:
  LibraryBuild(const gait::GaitLibraryConfig& config, const GaitLibraryOptions& options)
      : config_(config),
        options_(options),
        order_(gait::ContinuationOrder(config)),
        sidecar_(options.out + ".solutions.json") {
    for (const gait::ContinuationNode& node : order_) {
      Node n;
      n.config = gait::NodeConfig(config, node.length_index, node.width_index);
      n.key = NodeKey(n.config.target.step_length, n.config.target.step_width);
      nodes_.push_back(n);
    }
    Resume();
  }

  int Run() {
    // IPOPT's MUMPS is not thread-safe, so parallel solves run in child processes: each
    // solves one node and hands its result back through a file (ChildResultPath).
    std::map<pid_t, int> children;  // pid → node
    while (true) {
      while (static_cast<int>(children.size()) < std::max(1, options_.jobs) &&
             !InterruptRequested()) {
        const auto [k, from] = NextNode();
        if (k < 0) break;
        Node& node = nodes_[static_cast<size_t>(k)];
        node.state = State::kRunning;
        std::optional<gait::WarmStart> warm;
        node.from = "the walking pattern";
        if (from >= 0) {
          warm = nodes_[static_cast<size_t>(from)].solution;
          warm->barrier = config_.warm_start_barrier;
          warm->solved_config = nodes_[static_cast<size_t>(from)].config;
          node.from = nodes_[static_cast<size_t>(from)].key;
        }
        node.offered = from;
        node.neighbour = node.from;
        if (!config_.continuation && !node.from_neighbour) node.from = "the walking pattern";
        std::fprintf(stderr, "gait library: gait %d of %zu, %s m, from %s\n", k + 1, nodes_.size(),
                     node.key.c_str(), node.from.c_str());
        std::fflush(stderr);
        const pid_t pid = fork();
        if (pid < 0) throw std::runtime_error("gait library: fork failed");
        if (pid == 0) _exit(SolveInChild(k, warm ? &*warm : nullptr));
        children[pid] = k;
      }
      if (children.empty()) break;
      int status = 0;
      const pid_t pid = waitpid(-1, &status, 0);
      if (pid < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error("gait library: waitpid failed");
      }
      const auto child = children.find(pid);
      if (child == children.end()) continue;
      const int k = child->second;
      children.erase(child);
      if (!Collect(k, WIFEXITED(status) ? WEXITSTATUS(status) : -1)) continue;  // interrupted
      // Progress over the grid: this run's wall time per finished node (solves overlap).
      ++finished_;
      const auto pending = std::count_if(nodes_.begin(), nodes_.end(), [](const Node& n) {
        return n.state == State::kPending || n.state == State::kRunning;
      });
      std::fprintf(stderr, "gait library: %zu of %zu grid nodes done, ETA %.0f s\n",
                   nodes_.size() - pending, nodes_.size(),
                   Seconds(start_) / finished_ * static_cast<double>(pending));
    }
    ThrowIfInterrupted();
    int accepted = 0;
    double wall_time = 0.0;
    for (const Node& n : nodes_) {
      if (n.state == State::kSolved) {
        ++accepted;
        wall_time += n.gait["optimizer"]["result"]["wall_time_s"].get<double>();
      }
    }
    std::printf(
        "gait library: %d of %zu gaits accepted (%.0f s of optimisation; this run %.0f s wall, %d "
        "at a time) -> %s\n",
        accepted, nodes_.size(), wall_time, Seconds(start_), options_.jobs, options_.out.c_str());
    for (const Node& n : nodes_) {
      if (n.state == State::kRejected)
        std::printf("gait library: left out %s m: %s\n", n.key.c_str(), n.reason.c_str());
    }
    return accepted == static_cast<int>(nodes_.size()) ? 0 : 1;
  }

 private:
  enum class State { kPending, kRunning, kSolved, kRejected };
  struct Node {
    gait::GaitConfig config;
    std::string key;
    State state = State::kPending;
    nlohmann::json gait;                      // kSolved
    std::optional<gait::WarmStart> solution;  // kSolved, when known
    std::string reason, from;                 // kRejected: why; the start used
    std::string neighbour;                    // the solved neighbour offered as a start
    // Without continuation: the walking pattern's start failed, so try a neighbour's.
    bool from_neighbour = false;
    int offered = -1;           // the neighbour (node index) offered as its start, or -1
    std::vector<size_t> tried;  // neighbours whose solutions this node started from
  };

  static double Seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
  }

  // A neighbour of node k that is solved, or may still be, and has not been k's start.
  bool HasUntriedNeighbour(size_t k) const {
    for (size_t j = 0; j < nodes_.size(); ++j) {
      if (j == k || !Adjacent(j, k) || nodes_[j].state == State::kRejected) continue;
      if (std::find(nodes_[k].tried.begin(), nodes_[k].tried.end(), j) == nodes_[k].tried.end())
        return true;
    }
    return false;
  }

  bool Adjacent(size_t a, size_t b) const {
    return std::abs(order_[a].length_index - order_[b].length_index) +
               std::abs(order_[a].width_index - order_[b].width_index) ==
           1;
  }

  void Resume() {
    if (std::filesystem::exists(options_.out)) {
      const nlohmann::json old = ReadJson(options_.out);
      for (const auto& g : old.value("gaits", nlohmann::json::array())) {
        for (Node& n : nodes_) {
          const nlohmann::json& settings = g["optimizer"]["result"].contains("node_settings")
                                               ? g["optimizer"]["result"]["node_settings"]
                                               : g["optimizer"]["settings"];
          if (settings == gait::SettingsJson(n.config)) {
            n.state = State::kSolved;
            n.gait = g;
          }
        }
      }
      // Nodes the file left out after a walking-pattern start go straight to a neighbour's.
      for (const auto& r : old.value("rejected", nlohmann::json::array())) {
        for (Node& n : nodes_) {
          if (n.state == State::kPending &&
              r.value("warm_start", std::string()) == "the walking pattern" &&
              std::abs(r.value("step_length", 0.0) - n.config.target.step_length) < 1e-9 &&
              std::abs(r.value("step_width", 0.0) - n.config.target.step_width) < 1e-9) {
            n.from_neighbour = true;
          }
        }
      }
    }
    const auto kept = std::count_if(nodes_.begin(), nodes_.end(),
                                    [](const Node& n) { return n.state == State::kSolved; });
    if (kept > 0) {
      std::fprintf(stderr, "gait library: resuming: %zd of %zu gaits kept from %s\n",
                   static_cast<ssize_t>(kept), nodes_.size(), options_.out.c_str());
    }
    if (!std::filesystem::exists(sidecar_)) return;
    const nlohmann::json stored = ReadJson(sidecar_);
    const auto vector = [](const nlohmann::json& j) {
      const std::vector<double> v = j.get<std::vector<double>>();
      return Eigen::VectorXd(
          Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
    };
    for (Node& n : nodes_) {
      const auto it = stored.find(n.key);
      if (n.state != State::kSolved || it == stored.end() || !it->is_object()) continue;
      gait::WarmStart start;
      start.x = vector(it->at("x"));
      start.bound_lower_multipliers = vector(it->at("bound_lower_multipliers"));
      start.bound_upper_multipliers = vector(it->at("bound_upper_multipliers"));
      start.constraint_multipliers = vector(it->at("constraint_multipliers"));
      n.solution = start;
    }
  }

  // The next node to solve and where it starts from (-1: the walking pattern); -1 when
  // none is ready now.
  std::pair<int, int> NextNode() const {
    for (size_t k = 0; k < nodes_.size(); ++k) {
      if (nodes_[k].state != State::kPending) continue;
      bool waiting = false;
      for (size_t j = 0; j < nodes_.size(); ++j) {
        if (j == k || !Adjacent(j, k)) continue;
        const bool tried =
            std::find(nodes_[k].tried.begin(), nodes_[k].tried.end(), j) != nodes_[k].tried.end();
        if (nodes_[j].state == State::kSolved && nodes_[j].solution && !tried)
          return {static_cast<int>(k), static_cast<int>(j)};
        // Without continuation a node still waits for a neighbour (its fallback start).
        if (nodes_[j].state == State::kPending || nodes_[j].state == State::kRunning)
          waiting = true;
      }
      // The first node starts from the pattern; so does one whose neighbours all failed
      // (or were kept without their solutions).
      if (k == 0 || !waiting || (!config_.continuation && !nodes_[k].from_neighbour)) {
        return {static_cast<int>(k), -1};
      }
    }
    return {-1, -1};
  }

  // Named by the parent's pid, so the parent finds it and a crashed build leaves it recognisable.
  std::string ChildResultPath(int k) const {
    return options_.out + ".node" + std::to_string(k) + "-" + std::to_string(parent_pid_);
  }

  // In the child process: solve node k and write the result for the parent. Exit status
  // 0 written, 2 interrupted, 3 an error (on stderr).
  int SolveInChild(int k, const gait::WarmStart* warm) {
    try {
      const Node& node = nodes_[static_cast<size_t>(k)];
      const int total = static_cast<int>(nodes_.size());
      const int every = config_.gait.solver.print_every;
      const auto progress = [&](const gait::IterationInfo& info) {
        if (info.iteration % every == 0) {
          std::fprintf(
              stderr,
              "gait library: gait %d of %d iter %4d  objective %.4e  infeasibility %.2e  %.0f s\n",
              k + 1, total, info.iteration, info.objective, info.infeasibility, info.elapsed);
        }
        return !InterruptRequested();
      };
      // With continuation: from the neighbour. Without: from the walking pattern, and from
      // the neighbour where the pattern's inverse kinematics cannot reach the step.
      const bool continue_from_neighbour = warm && (config_.continuation || node.from_neighbour);
      std::string start = continue_from_neighbour ? node.from : "the walking pattern";
      gait::GaitResult result;
      if (continue_from_neighbour) {
        try {
          result = gait::OptimizeGait(node.config, progress, warm);
        } catch (const std::runtime_error& e) {
          // The neighbour's solution shifted by the patterns' difference needs this node's
          // pattern; where its inverse kinematics fails, the neighbour's solution as it is.
          if (!warm->solved_config) throw;
          std::fprintf(stderr, "gait library: gait %d: %s; from %s's solution unshifted\n", k + 1,
                       e.what(), node.from.c_str());
          gait::WarmStart unshifted = *warm;
          unshifted.solved_config.reset();
          result = gait::OptimizeGait(node.config, progress, &unshifted);
        }
      } else {
        try {
          result = gait::OptimizeGait(node.config, progress, nullptr);
        } catch (const std::runtime_error& e) {
          if (!warm) throw;
          std::fprintf(stderr, "gait library: gait %d: %s; starting from %s instead\n", k + 1,
                       e.what(), node.neighbour.c_str());
          gait::WarmStart neighbour = *warm;
          neighbour.solved_config.reset();  // the prediction needs the pattern too
          result = gait::OptimizeGait(node.config, progress, &neighbour);
          start = node.neighbour;
        }
      }
      if (InterruptRequested()) return 2;
      gait::GaitPosture posture = gait::MeasurePosture(result.gait, node.config.model);
      // A converged gait whose torso leans past the limit (the pelvis and waist bounds
      // add up to about the limit in pitch alone) is solved once more from its own
      // solution with both bounds 10 % tighter.
      if (result.converged && posture.max_torso_lean > config_.max_torso_lean) {
        gait::GaitConfig tighter = node.config;
        tighter.bounds.torso_angle *= 0.9;
        if (std::isfinite(tighter.bounds.waist_angle)) tighter.bounds.waist_angle *= 0.9;
        std::fprintf(
            stderr,
            "gait library: gait %d leans %.4f rad; again with torso bounds %.4f and %.4f rad\n",
            k + 1, posture.max_torso_lean, tighter.bounds.torso_angle, tighter.bounds.waist_angle);
        gait::WarmStart own;
        own.x = result.solution;
        own.bound_lower_multipliers = result.bound_lower_multipliers;
        own.bound_upper_multipliers = result.bound_upper_multipliers;
        own.constraint_multipliers = result.constraint_multipliers;
        own.barrier = config_.warm_start_barrier;
        gait::GaitResult again = gait::OptimizeGait(tighter, progress, &own);
        if (InterruptRequested()) return 2;
        again.wall_time += result.wall_time;
        again.iterations += result.iterations;
        again.gait["optimizer"]["result"]["wall_time_s"] = again.wall_time;
        again.gait["optimizer"]["result"]["iterations"] = again.iterations;
        result = std::move(again);
        posture = gait::MeasurePosture(result.gait, node.config.model);
        start += ", then again from its own solution with tighter torso bounds";
      }
      const auto list = [](const Eigen::VectorXd& v) {
        return std::vector<double>(v.data(), v.data() + v.size());
      };
      const nlohmann::json out = {{"gait", result.gait},
                                  {"start", start},
                                  {"converged", result.converged},
                                  {"status", result.status},
                                  {"iterations", result.iterations},
                                  {"constraint_violation", result.constraint_violation},
                                  {"worst_constraint", result.worst_constraint},
                                  {"wall_time", result.wall_time},
                                  {"wall_time_exceeded", result.wall_time_exceeded},
                                  {"max_torso_lean", posture.max_torso_lean},
                                  {"min_knee", posture.min_knee},
                                  {"x", list(result.solution)},
                                  {"bound_lower_multipliers", list(result.bound_lower_multipliers)},
                                  {"bound_upper_multipliers", list(result.bound_upper_multipliers)},
                                  {"constraint_multipliers", list(result.constraint_multipliers)}};
      WriteJson(ChildResultPath(k), out);
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "gait library: gait %d: %s\n", k + 1, e.what());
      WriteJson(ChildResultPath(k), {{"error", e.what()}});
      return 0;
    }
  }

  // In the parent: take node k's result from its child (exit status `code`); false when
  // the child was interrupted (the node is pending again).
  bool Collect(int k, int code) {
    Node& node = nodes_[static_cast<size_t>(k)];
    const std::string path = ChildResultPath(k);
    if (code != 0 || !std::filesystem::exists(path)) {
      std::filesystem::remove(path);
      node.state = State::kPending;
      if (code == 2 || InterruptRequested()) return false;  // interrupted: a rerun solves it
      throw std::runtime_error("gait library: the solve of " + node.key + " m failed (exit " +
                               std::to_string(code) + ")");
    }
    const nlohmann::json r = ReadJson(path);
    std::filesystem::remove(path);
    if (r.contains("error")) {
      node.state = State::kRejected;
      node.reason = r["error"].get<std::string>();
      std::fprintf(stderr, "gait library: gait %d of %zu, %s m: left out: %s\n", k + 1,
                   nodes_.size(), node.key.c_str(), node.reason.c_str());
      Write();
      return true;
    }
    node.from = r["start"].get<std::string>();
    if (node.offered >= 0 && node.from.rfind("the walking pattern", 0) != 0)
      node.tried.push_back(static_cast<size_t>(node.offered));
    const auto vector = [](const nlohmann::json& j) {
      const std::vector<double> v = j.get<std::vector<double>>();
      return Eigen::VectorXd(
          Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
    };
    gait::GaitResult result;
    result.gait = r["gait"];
    result.converged = r["converged"].get<bool>();
    result.status = r["status"].get<std::string>();
    result.iterations = r["iterations"].get<int>();
    result.constraint_violation = r["constraint_violation"].get<double>();
    result.worst_constraint = r["worst_constraint"].get<std::string>();
    result.wall_time = r["wall_time"].get<double>();
    result.wall_time_exceeded = r["wall_time_exceeded"].get<bool>();
    gait::GaitPosture posture{r["max_torso_lean"].get<double>(), r["min_knee"].get<double>()};
    const std::string reason = gait::RejectionReason(config_, node.config, result, posture);
    std::fprintf(stderr,
                 "gait library: gait %d of %zu, %s m: %s, %d iterations, violation %.2e, torso "
                 "lean %.3f rad, %.1f s%s%s\n",
                 k + 1, nodes_.size(), node.key.c_str(), result.status.c_str(), result.iterations,
                 result.constraint_violation, posture.max_torso_lean, result.wall_time,
                 reason.empty() ? "" : "; left out: ", reason.c_str());
    if (reason.empty()) {
      node.state = State::kSolved;
      node.gait = result.gait;
      node.gait["optimizer"]["result"]["warm_start"] = node.from;
      node.gait["optimizer"]["result"]["max_torso_lean"] = posture.max_torso_lean;
      node.gait["optimizer"]["result"]["min_knee"] = posture.min_knee;
      // The grid node's settings (optimizer.settings holds those of the last solve).
      node.gait["optimizer"]["result"]["node_settings"] = gait::SettingsJson(node.config);
      gait::WarmStart solution;
      solution.x = vector(r["x"]);
      solution.bound_lower_multipliers = vector(r["bound_lower_multipliers"]);
      solution.bound_upper_multipliers = vector(r["bound_upper_multipliers"]);
      solution.constraint_multipliers = vector(r["constraint_multipliers"]);
      node.solution = solution;
    } else if (!config_.continuation && !node.from_neighbour &&
               node.from == "the walking pattern") {
      // Solved again from a converged neighbour (when one is, or becomes, available).
      node.state = State::kPending;
      node.from_neighbour = true;
      node.reason = reason;
    } else if (!config_.continuation && HasUntriedNeighbour(static_cast<size_t>(k))) {
      // Failed from one neighbour's solution: once more from another's.
      node.state = State::kPending;
      node.from_neighbour = true;
      node.reason = reason;
    } else {
      node.state = State::kRejected;
      node.reason = reason;
    }
    Write();
    return true;
  }

  // Both files, each replaced whole. Called with the lock held.
  void Write() const {
    nlohmann::json gaits = nlohmann::json::array(), rejected = nlohmann::json::array();
    nlohmann::json solutions = nlohmann::json::object();
    double wall_time = 0.0;
    const auto list = [](const Eigen::VectorXd& v) {
      return std::vector<double>(v.data(), v.data() + v.size());
    };
    for (const Node& n : nodes_) {
      if (n.state == State::kSolved) {
        gaits.push_back(n.gait);
        wall_time += n.gait["optimizer"]["result"]["wall_time_s"].get<double>();
        if (n.solution) {
          solutions[n.key] = {
              {"x", list(n.solution->x)},
              {"bound_lower_multipliers", list(n.solution->bound_lower_multipliers)},
              {"bound_upper_multipliers", list(n.solution->bound_upper_multipliers)},
              {"constraint_multipliers", list(n.solution->constraint_multipliers)}};
        }
      } else if (n.state == State::kRejected) {
        rejected.push_back({{"step_length", n.config.target.step_length},
                            {"step_width", n.config.target.step_width},
                            {"warm_start", n.from},
                            {"reason", n.reason}});
      }
    }
    WriteAtomically(sidecar_, solutions);
    WriteAtomically(options_.out, LibraryJson(config_, gaits, rejected, wall_time));
  }

  const gait::GaitLibraryConfig& config_;
  const GaitLibraryOptions& options_;
  std::vector<gait::ContinuationNode> order_;
  std::string sidecar_;
  std::vector<Node> nodes_;
  pid_t parent_pid_ = getpid();
  int finished_ = 0;  // solves collected in this run
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

int GaitLibraryCommand(const GaitLibraryOptions& options) {
  const gait::GaitLibraryConfig config = gait::LoadGaitLibraryConfig(options.config);
  const std::filesystem::path out(options.out);
  const std::filesystem::path parent = out.has_parent_path() ? out.parent_path() : ".";
  if (!std::filesystem::is_directory(parent)) {
    throw InputError("<command line>", 0, "--out",
                     "directory " + parent.string() + " does not exist");
  }
  if (options.jobs < 1 || options.jobs > 64)
    throw InputError("<command line>", 0, "--jobs", "expected 1 to 64");
  LibraryBuild build(config, options);
  return build.Run();
}

}  // namespace

void AddGaitCommands(CLI::App& app, CommandAction* selected) {
  CLI::App* gait_cmd = app.add_subcommand("gait", "Periodic gait design");
  gait_cmd->require_subcommand(1);
  auto options = std::make_shared<GaitOptimizeOptions>();
  CLI::App* optimize = gait_cmd->add_subcommand(
      "optimize",
      "HZD gait optimisation (direct collocation, IPOPT); exit 1 if it does not converge");
  optimize->add_option("--config", options->config,
                       "gait config TOML (default: built-in settings)");
  optimize->add_option("--out", options->out, "gait file to write (JSON)")->required();
  optimize->callback([=] { *selected = [options] { return GaitOptimizeCommand(*options); }; });
  auto library_options = std::make_shared<GaitLibraryOptions>();
  CLI::App* library = gait_cmd->add_subcommand(
      "library",
      "HZD gaits over a grid of step length x width, each from its walking pattern or a converged "
      "neighbour; "
      "progress on stderr; "
      "rerun with the same --out to resume; exit 1 if a grid node was left out");
  library
      ->add_option("--config", library_options->config,
                   "gait library config TOML (models/durus/gait_library.toml)")
      ->required();
  library
      ->add_option("--out", library_options->out,
                   "library file to write (JSON), rewritten after every gait")
      ->required();
  library->add_option("--jobs", library_options->jobs, "gaits optimised at a time (default 2)");
  library->callback(
      [=] { *selected = [library_options] { return GaitLibraryCommand(*library_options); }; });
}

}  // namespace stonewalk
