// zimp analyze zmp --state FILE.json [--json]
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "analyze_verbs.hpp"
#include "zimp/common/json.hpp"
#include "zimp/core/support_polygon.hpp"
#include "zimp/core/zmp.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"

namespace zimp::cli {
namespace {

struct ZmpOptions {
  std::string state_path;
  bool json = false;
};

int run_zmp(const ZmpOptions& opt) {
  const nlohmann::json doc = parse_json(read_text_file(opt.state_path), opt.state_path);
  const JsonFields in(doc, opt.state_path);
  ZmpInput z;
  z.mass = in.positive("mass");
  z.com = in.vec3("com");
  z.com_acc = in.vec3("com_acc");
  if (in.has("f_ext")) z.external.force = in.vec3("f_ext");
  if (in.has("p_ext")) z.external.point = in.vec3("p_ext");
  if (in.has("f_ext") && !in.has("p_ext")) in.fail("p_ext", "missing (needed with f_ext)");
  const std::vector<Vec3> feet_list = in.vec3_list("feet", kNumLegs);
  const std::vector<bool> contact_list = in.flags("contact", kNumLegs);

  std::array<Vec3, kNumLegs> feet;
  std::array<bool, kNumLegs> contact{};
  std::vector<Vec3> stance;
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    feet[i] = feet_list[i];
    contact[i] = contact_list[i];
    if (contact[i]) stance.push_back(feet[i]);
  }
  if (stance.empty()) in.fail("contact", "no foot in contact: there is no support polygon");

  // The ground: the plane through the stance feet (horizontal through their mean height when
  // fewer than three, or when they are level).
  ReferencePlane plane = fit_reference_plane(stance);
  if (stance.size() < 3) {
    double mean_z = 0.0;
    for (const Vec3& p : stance) mean_z += p.z();
    plane = {Vec3(0, 0, mean_z / static_cast<double>(stance.size())), Vec3::UnitZ()};
  }
  const Vec3 zmp = zmp_general(z, plane.point, plane.normal);
  if (!zmp.allFinite()) in.fail("mass", "the ground carries no load (normal force is zero): the ZMP is undefined");
  const SupportPolygon polygon = support_polygon(feet, contact, plane);
  const double margin = support_polygon_margin(polygon, project_to_plane(plane, zmp));

  nlohmann::json out;
  out["zmp"] = {zmp.x(), zmp.y()};
  out["zmp_point"] = {zmp.x(), zmp.y(), zmp.z()};
  out["margin"] = margin;
  out["feet_in_contact"] = stance.size();
  out["plane"] = {{"point", {plane.point.x(), plane.point.y(), plane.point.z()}},
                  {"normal", {plane.normal.x(), plane.normal.y(), plane.normal.z()}}};
  nlohmann::json vertices = nlohmann::json::array();
  for (const Vec2& v : polygon.vertices) vertices.push_back({v.x(), v.y()});
  out["support_polygon"] = vertices;
  if (opt.json) {
    print_json(out);
  } else {
    std::cout << "ZMP (" << zmp.x() << ", " << zmp.y() << ") m, margin " << margin << " m with " << stance.size()
              << " feet in contact" << (margin < 0 ? " (outside the support polygon)" : "") << "\n";
  }
  return kExitOk;
}

}  // namespace

void register_analyze_zmp(CLI::App& analyze, int& exit_code) {
  auto opt = std::make_shared<ZmpOptions>();
  CLI::App* sub = analyze.add_subcommand("zmp", "ZMP and signed support-polygon margin of one state (JSON)");
  sub->add_option("--state", opt->state_path,
                  "JSON: mass, com, com_acc, feet (FR, FL, RR, RL), contact, optional f_ext and p_ext (world frame)")
      ->required();
  sub->add_flag("--json", opt->json, "print one JSON document");
  sub->callback([opt, &exit_code] { exit_code = run_zmp(*opt); });
}

}  // namespace zimp::cli
