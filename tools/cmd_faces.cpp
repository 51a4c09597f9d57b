#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "cli_support.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/scene.hpp"

namespace graspless::cli {
namespace {

// `+ 0.0` prints a negative zero (the -x face's normal has -0 components) as 0.
Eigen::Vector3d tidy(const Eigen::Vector3d& v) { return v + Eigen::Vector3d::Zero(); }

nlohmann::json vector_json(const Eigen::Vector3d& v) {
  const Eigen::Vector3d t = tidy(v);
  return {t.x(), t.y(), t.z()};
}

// Where a fingertip may go on a face, or why it may go nowhere.
struct UsableRegion {
  std::optional<UvBox> box;
  std::string unusable_because;
};

UsableRegion usable_region(const Body& body, int index, const FingerSpec& fingers) {
  if (auto reason = body.unusable_reason(index)) return {std::nullopt, *reason};
  const UvBox box = body.usable_box(index, fingers);
  if (box.empty()) {
    return {std::nullopt,
            "no point lies edge_margin inside its edges with the fingertip above the floor"};
  }
  return {box, ""};
}

nlohmann::json faces_json(const Body& body, const FingerSpec& fingers) {
  nlohmann::json faces = nlohmann::json::array();
  for (int i = 0; i < body.face_count(); ++i) {
    const Face& face = body.face(i);
    nlohmann::json entry = {{"index", i},
                            {"normal", vector_json(face.normal)},
                            {"centroid", vector_json(face.center)},
                            {"area", polygon_area(face.outline)},
                            {"t1", vector_json(face.t1)},
                            {"t2", vector_json(face.t2)}};
    nlohmann::json outline = nlohmann::json::array();
    for (const Eigen::Vector2d& p : face.outline) outline.push_back({p.x(), p.y()});
    entry["outline"] = outline;
    const UsableRegion region = usable_region(body, i, fingers);
    if (const auto& box = region.box) {
      entry["usable"] = {{"u", {box->lo.x(), box->hi.x()}}, {"v", {box->lo.y(), box->hi.y()}}};
    } else {
      entry["usable"] = nullptr;
      entry["unusable_because"] = region.unusable_because;
    }
    faces.push_back(entry);
  }
  return faces;
}

void print_text(const Body& body, const FingerSpec& fingers) {
  std::printf("%d faces; a finger point is centroid + u t1 + v t2\n", body.face_count());
  for (int i = 0; i < body.face_count(); ++i) {
    const Face& face = body.face(i);
    const Eigen::Vector3d n = tidy(face.normal);
    const Eigen::Vector3d c = tidy(face.center);
    const Eigen::Vector3d t1 = tidy(face.t1);
    const Eigen::Vector3d t2 = tidy(face.t2);
    std::printf("face %d: normal (%.4g, %.4g, %.4g)  centroid (%.4g, %.4g, %.4g)  area %.6g\n", i,
                n.x(), n.y(), n.z(), c.x(), c.y(), c.z(), polygon_area(face.outline));
    std::printf("  t1 (%.4g, %.4g, %.4g)  t2 (%.4g, %.4g, %.4g)\n", t1.x(), t1.y(), t1.z(), t2.x(),
                t2.y(), t2.z());
    const UsableRegion region = usable_region(body, i, fingers);
    if (const auto& box = region.box) {
      std::printf("  usable: u in [%.6g, %.6g], v in [%.6g, %.6g] (inside the outline)\n",
                  box->lo.x(), box->hi.x(), box->lo.y(), box->hi.y());
    } else {
      std::printf("  not usable: %s\n", region.unusable_because.c_str());
    }
  }
}

}  // namespace

void add_faces_command(CLI::App& app, Action& action) {
  auto* command = app.add_subcommand(
      "faces",
      "List the object's faces as --finger and plan files number them: outward normal, centroid, "
      "area, the face frame (t1, t2) and the (u, v) region where a fingertip may go.");
  struct Arguments {
    std::string scene;
    bool json = false;
  };
  auto args = std::make_shared<Arguments>();
  command->add_option("scene", args->scene, "Scene file (JSON)")->required();
  command->add_flag("--json", args->json,
                    "Print one JSON object {faces: [{index, normal, centroid, area, t1, t2, "
                    "outline, usable: {u: [lo, hi], v: [lo, hi]} or null, unusable_because}]}");
  command->callback([args, &action] {
    action = [args] {
      const Scene scene = load_scene(args->scene);
      const Body body(scene.object);
      if (args->json) {
        std::cout << nlohmann::json{{"faces", faces_json(body, scene.fingers)}}.dump() << "\n";
      } else {
        print_text(body, scene.fingers);
      }
      return kSuccess;
    };
  });
}

}  // namespace graspless::cli
