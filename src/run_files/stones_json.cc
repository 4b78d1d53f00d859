#include "run_files/stones_json.h"

#include <cmath>

#include "core/error.h"
#include "core/json_file.h"
#include "terrain/polygon.h"

namespace stonewalk::run_files {
namespace {

using nlohmann::json;
using terrain::Course;
using terrain::CourseSpec;
using terrain::Platform;
using terrain::Polygon;
using terrain::Range;
using terrain::Stone;

double Rounded(double value) { return std::round(value * 1e6) / 1e6 + 0.0; }  // no -0

json Point(const Eigen::Vector2d& p) { return json::array({Rounded(p.x()), Rounded(p.y())}); }

json Point(const Eigen::Vector3d& p) {
  return json::array({Rounded(p.x()), Rounded(p.y()), Rounded(p.z())});
}

json PolygonJson(const Polygon& polygon) {
  json out = json::array();
  for (const Eigen::Vector2d& p : polygon) out.push_back(Point(p));
  return out;
}

json RangeJson(const Range& range) {
  return {{"min", Rounded(range.min)}, {"max", Rounded(range.max)}};
}

json SpecJson(const CourseSpec& spec) {
  json targets = json::array();
  for (const auto& step : spec.targets) {
    targets.push_back(json::array({Rounded(step[0]), Rounded(step[1])}));
  }
  return {{"seed", spec.seed},
          {"steps", spec.steps},
          {"tolerance", Rounded(spec.tolerance)},
          {"length", RangeJson(spec.length)},
          {"width", RangeJson(spec.width)},
          {"targets", targets},
          {"left_start", Point(spec.left_start)},
          {"right_start", Point(spec.right_start)},
          {"foot_length", Rounded(spec.foot_length)},
          {"foot_width", Rounded(spec.foot_width)},
          {"window_margin", Rounded(spec.window_margin)},
          {"seam", Rounded(spec.seam)},
          {"top_z", Rounded(spec.top_z)},
          {"pit_floor_z", Rounded(spec.pit_floor_z)},
          {"stone_padding", RangeJson(spec.stone_padding)},
          {"min_stone_vertices", spec.min_stone_vertices},
          {"max_stone_vertices", spec.max_stone_vertices},
          {"platform_back", Rounded(spec.platform_back)},
          {"platform_side", Rounded(spec.platform_side)}};
}

// Typed access to a JSON tree that reports the full key path on failure.
class Reader {
 public:
  Reader(const json& node, std::string path, const std::string& file)
      : node_(node), path_(std::move(path)), file_(file) {}

  Reader operator[](const std::string& key) const {
    if (!node_.is_object()) Fail("must be an object");
    const auto it = node_.find(key);
    if (it == node_.end()) Reader(node_, Join(key), file_).Fail("is missing");
    return Reader(*it, Join(key), file_);
  }
  Reader operator[](size_t index) const {
    return Reader(node_.at(index), path_ + "[" + std::to_string(index) + "]", file_);
  }
  size_t ArraySize(size_t min_size = 0) const {
    if (!node_.is_array()) Fail("must be an array");
    if (node_.size() < min_size) Fail("needs at least " + std::to_string(min_size) + " entries");
    return node_.size();
  }
  double Number() const {
    if (!node_.is_number() || !std::isfinite(node_.get<double>())) Fail("must be a finite number");
    return node_.get<double>();
  }
  int Integer() const {
    if (!node_.is_number_integer()) Fail("must be an integer");
    return node_.get<int>();
  }
  std::uint64_t Unsigned() const {
    if (!node_.is_number_unsigned()) Fail("must be a non-negative integer");
    return node_.get<std::uint64_t>();
  }
  bool Boolean() const {
    if (!node_.is_boolean()) Fail("must be true or false");
    return node_.get<bool>();
  }
  std::string String() const {
    if (!node_.is_string()) Fail("must be a string");
    return node_.get<std::string>();
  }
  Eigen::Vector2d Point2() const {
    if (ArraySize() != 2) Fail("must be [x, y]");
    return {(*this)[0].Number(), (*this)[1].Number()};
  }
  Eigen::Vector3d Point3() const {
    if (ArraySize() != 3) Fail("must be [x, y, z]");
    return {(*this)[0].Number(), (*this)[1].Number(), (*this)[2].Number()};
  }
  Range RangeValue() const { return {(*this)["min"].Number(), (*this)["max"].Number()}; }
  // A counter-clockwise convex polygon with at least three vertices.
  Polygon ConvexPolygon() const {
    Polygon polygon;
    for (size_t i = 0; i < ArraySize(3); ++i) polygon.push_back((*this)[i].Point2());
    for (size_t i = 0; i < polygon.size(); ++i) {
      const Eigen::Vector2d a = polygon[(i + 1) % polygon.size()] - polygon[i];
      const Eigen::Vector2d b =
          polygon[(i + 2) % polygon.size()] - polygon[(i + 1) % polygon.size()];
      if (a.x() * b.y() - a.y() * b.x() < -1e-9) {
        Fail("must be convex and counter-clockwise (vertex " + std::to_string(i + 1) + ")");
      }
    }
    if (terrain::SignedArea(polygon) <= 0.0) Fail("must enclose a positive counter-clockwise area");
    return polygon;
  }
  std::vector<int> IndexList(int stone_count) const {
    std::vector<int> indices;
    for (size_t i = 0; i < ArraySize(); ++i) {
      const int index = (*this)[i].Integer();
      if (index < 0 || index >= stone_count) (*this)[i].Fail("is not a stone index");
      indices.push_back(index);
    }
    return indices;
  }
  [[noreturn]] void Fail(const std::string& what) const { throw InputError(file_, 0, path_, what); }

 private:
  std::string Join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const json& node_;
  std::string path_;
  const std::string& file_;
};

CourseSpec SpecFromJson(const Reader& in, const std::string& file) {
  CourseSpec spec;
  spec.seed = in["seed"].Unsigned();
  spec.steps = in["steps"].Integer();
  spec.tolerance = in["tolerance"].Number();
  spec.length = in["length"].RangeValue();
  spec.width = in["width"].RangeValue();
  const Reader targets = in["targets"];
  for (size_t i = 0; i < targets.ArraySize(); ++i) {
    const Eigen::Vector2d step = targets[i].Point2();
    spec.targets.push_back({step.x(), step.y()});
  }
  spec.left_start = in["left_start"].Point2();
  spec.right_start = in["right_start"].Point2();
  spec.foot_length = in["foot_length"].Number();
  spec.foot_width = in["foot_width"].Number();
  spec.window_margin = in["window_margin"].Number();
  spec.seam = in["seam"].Number();
  spec.top_z = in["top_z"].Number();
  spec.pit_floor_z = in["pit_floor_z"].Number();
  spec.stone_padding = in["stone_padding"].RangeValue();
  spec.min_stone_vertices = in["min_stone_vertices"].Integer();
  spec.max_stone_vertices = in["max_stone_vertices"].Integer();
  spec.platform_back = in["platform_back"].Number();
  spec.platform_side = in["platform_side"].Number();
  spec.source = file;
  ValidateCourseSpec(spec);
  return spec;
}

}  // namespace

json StonesToJson(const Course& course) {
  json stones = json::array();
  for (const Stone& stone : course.stones) {
    stones.push_back({{"index", stone.index},
                      {"foot", ToString(stone.foot)},
                      {"target", Point(stone.target)},
                      {"tolerance", Rounded(stone.tolerance)},
                      {"top_z", Rounded(stone.top_z)},
                      {"top_polygon", PolygonJson(stone.top_polygon)},
                      {"support_polygon", PolygonJson(stone.support_polygon)},
                      {"merged_with", stone.merged_with},
                      {"merged_with_platform", stone.merged_with_platform},
                      {"center", Point(stone.center)},
                      {"half_size", Point(stone.half_size)},
                      {"target_length", Rounded(stone.target_length)},
                      {"target_width", Rounded(stone.target_width)}});
  }
  const Platform& platform = course.start_platform;
  return {{"spec", SpecJson(course.spec)},
          {"start_platform",
           {{"top_z", Rounded(platform.top_z)},
            {"top_polygon", PolygonJson(platform.top_polygon)},
            {"merged_with", platform.merged_with},
            {"center", Point(platform.center)},
            {"half_size", Point(platform.half_size)}}},
          {"pit_floor_z", Rounded(course.pit_floor_z)},
          {"bottom_z", Rounded(course.bottom_z)},
          {"stones", stones}};
}

Course StonesFromJson(const json& document, const std::string& file_for_errors) {
  const Reader in(document, "", file_for_errors);
  Course course;
  course.spec = SpecFromJson(in["spec"], file_for_errors);
  course.pit_floor_z = in["pit_floor_z"].Number();
  course.bottom_z = in["bottom_z"].Number();
  if (course.bottom_z >= course.spec.top_z) in["bottom_z"].Fail("must lie below top_z");
  const Reader stones = in["stones"];
  const int stone_count = static_cast<int>(stones.ArraySize(1));
  if (stone_count != course.spec.steps) stones.Fail("must hold spec.steps stones");
  for (int k = 0; k < stone_count; ++k) {
    const Reader record = stones[k];
    Stone stone;
    stone.index = record["index"].Integer();
    if (stone.index != k) record["index"].Fail("must equal the position in the list");
    const std::string foot = record["foot"].String();
    if (foot != "left" && foot != "right") record["foot"].Fail("must be \"left\" or \"right\"");
    stone.foot = foot == "left" ? Foot::kLeft : Foot::kRight;
    stone.target = record["target"].Point2();
    stone.tolerance = record["tolerance"].Number();
    stone.top_z = record["top_z"].Number();
    stone.top_polygon = record["top_polygon"].ConvexPolygon();
    stone.support_polygon = record["support_polygon"].ConvexPolygon();
    stone.merged_with = record["merged_with"].IndexList(stone_count);
    stone.merged_with_platform = record["merged_with_platform"].Boolean();
    stone.center = record["center"].Point3();
    stone.half_size = record["half_size"].Point3();
    if (stone.half_size.minCoeff() <= 0.0) record["half_size"].Fail("must be positive");
    stone.target_length = record["target_length"].Number();
    stone.target_width = record["target_width"].Number();
    course.stones.push_back(stone);
  }
  const Reader platform_in = in["start_platform"];
  Platform& platform = course.start_platform;
  platform.top_z = platform_in["top_z"].Number();
  platform.top_polygon = platform_in["top_polygon"].ConvexPolygon();
  platform.merged_with = platform_in["merged_with"].IndexList(stone_count);
  platform.center = platform_in["center"].Point3();
  platform.half_size = platform_in["half_size"].Point3();
  return course;
}

void WriteStonesJson(const std::string& path, const Course& course) {
  WriteJson(path, StonesToJson(course));
}

Course ReadStonesJson(const std::string& path) { return StonesFromJson(ReadJson(path), path); }

}  // namespace stonewalk::run_files
