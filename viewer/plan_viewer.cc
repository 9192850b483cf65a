// SPDX-License-Identifier: BSD-3-Clause
#include "viewer/plan_viewer.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <string_view>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/se3.h"
#include "grasp/quality.h"
#include "grasp/wrench.h"
#include "viewer/web_assets_internal.h"

namespace dexplan {
namespace {

using nlohmann::json;

// Play time of one segment between waypoints a and b: its slowest part at the given speeds.
double SegmentDuration(const PlanWaypoint& a, const PlanWaypoint& b, const ViewerOptions& o) {
  double d = (b.X_WO.translation() - a.X_WO.translation()).norm() / o.translation_speed;
  d = std::max(d, RotationAngle(a.X_WO.linear().transpose() * b.X_WO.linear()) /
                      o.rotation_speed);
  for (std::size_t f = 0; f < a.q.size(); ++f) {
    d = std::max(d, (b.q[f] - a.q[f]).cwiseAbs().maxCoeff() / o.joint_speed);
  }
  return d;
}

// The plan must fit the hand before anything indexes it (LoadPlan checks this already; a
// hand-built Plan may not).
void CheckPlanFitsHand(const Plan& plan, const HandModel& hand) {
  if (plan.steps.empty()) throw InputError("plan: expected at least one step, got none");
  const int n = hand.num_fingers();
  for (std::size_t s = 0; s < plan.steps.size(); ++s) {
    const PlanStep& step = plan.steps[s];
    if (step.waypoints.size() < 2) {
      throw InputError(fmt::format("plan: steps[{}].waypoints: expected at least 2, got {}", s,
                                   step.waypoints.size()));
    }
    if (static_cast<int>(step.contacts.size()) != n) {
      throw InputError(fmt::format("plan: steps[{}].contacts: expected {} fingers, got {}", s, n,
                                   step.contacts.size()));
    }
    if (step.type == PlanStep::Type::kRegrasp && (step.finger < 0 || step.finger >= n)) {
      throw InputError(fmt::format("plan: steps[{}].finger: no finger {}", s, step.finger));
    }
    for (std::size_t w = 0; w < step.waypoints.size(); ++w) {
      const PlanWaypoint& wp = step.waypoints[w];
      if (static_cast<int>(wp.q.size()) != n) {
        throw InputError(fmt::format("plan: steps[{}].waypoints[{}].q: expected {} fingers, got {}",
                                     s, w, n, wp.q.size()));
      }
      for (int f = 0; f < n; ++f) {
        if (wp.q[f].size() != hand.num_joints(f)) {
          throw InputError(fmt::format(
              "plan: steps[{}].waypoints[{}].q.{}: expected {} joints, got {}", s, w,
              hand.finger(f).name, hand.num_joints(f), wp.q[f].size()));
        }
      }
    }
  }
}

// eps_L1 of a step's holding contacts, with the object model's normals (as the validator).
double StepEpsL1(const Problem& problem, const PlanStep& step, const ViewerOptions& options,
                 const WrenchScale& scale) {
  std::vector<PointContact> points;
  for (const auto& contact : step.contacts) {
    if (!contact) continue;
    const ClosestPoint closest = problem.object.FindClosestPoint(contact->p_OS);
    points.push_back({contact->p_OS, -closest.point.n_O});
  }
  if (points.empty()) return 0.0;
  QualityOptions quality;
  quality.compute_eps_linf = false;
  const QualityResult result =
      EvaluateGraspQuality(points, options.contact, scale, quality, "plan contacts");
  return result.force_closure ? result.eps_l1 : 0.0;
}

double Round6(double x) { return std::round(x * 1e6) / 1e6; }

json Vec(const Eigen::Vector3d& v) {
  return json::array({Round6(v.x()), Round6(v.y()), Round6(v.z())});
}

// A pose as [x, y, z, qx, qy, qz, qw] (three.js' quaternion order), the quaternion with
// qw >= 0 so that equal rotations give equal numbers.
void AppendPose(const Eigen::Isometry3d& X, json* out) {
  Eigen::Quaterniond q(X.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d& p = X.translation();
  for (double v : {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()}) out->push_back(Round6(v));
}

json Pose(const Eigen::Isometry3d& X) {
  json out = json::array();
  AppendPose(X, &out);
  return out;
}

// "</script" would end the inline <script> element early; "<\/script" means the same in JS
// strings, regular expressions and comments, the only places it can occur.
// "<!--" inside a script changes how HTML parsers look for its end; none of the embedded
// files has one (checked, DEMAND).
std::string EscapeScriptText(std::string text) {
  DEXPLAN_DEMAND(text.find("<!--") == std::string::npos);
  for (std::size_t pos = 0; (pos = text.find("</", pos)) != std::string::npos; pos += 2) {
    std::string tail = text.substr(pos + 2, 6);
    std::transform(tail.begin(), tail.end(), tail.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (tail == "script") text.replace(pos, 2, "<\\/");
  }
  return text;
}

std::string HtmlEscape(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Replaces every `from '<from>'` import in a module's text by `from '<to>'`; the pinned
// three.js has them (checked: a mismatch after an upgrade is a bug, caught by the tests).
std::string ReplaceImport(std::string text, std::string_view from, std::string_view to) {
  const std::string old_text = fmt::format("from '{}'", from);
  const std::string new_text = fmt::format("from '{}'", to);
  int count = 0;
  for (std::size_t pos = 0; (pos = text.find(old_text, pos)) != std::string::npos;
       pos += new_text.size(), ++count) {
    text.replace(pos, old_text.size(), new_text);
  }
  DEXPLAN_DEMAND(count > 0);
  return text;
}

}  // namespace

void ViewerOptions::Validate(const std::string& where) const {
  if (max_frames < 2) {
    throw InputError(fmt::format("{}: max_frames: expected an integer >= 2, got {}", where,
                                 max_frames));
  }
  if (max_quality_steps < 1) {
    throw InputError(fmt::format("{}: max_quality_steps: expected an integer >= 1, got {}",
                                 where, max_quality_steps));
  }
  const std::pair<const char*, double> positive[] = {{"frame_rate", frame_rate},
                                                     {"translation_speed", translation_speed},
                                                     {"rotation_speed", rotation_speed},
                                                     {"joint_speed", joint_speed}};
  for (const auto& [name, value] : positive) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw InputError(
          fmt::format("{}: {}: expected a finite number > 0, got {}", where, name, value));
    }
  }
  contact.Validate(where + ": contact");
}

PlanScene BuildPlanScene(const Problem& problem, const Plan& plan, const ViewerOptions& options) {
  options.Validate();
  const HandModel& hand = problem.hand;
  CheckPlanFitsHand(plan, hand);
  const int num_fingers = hand.num_fingers();

  PlanScene scene;
  scene.title = fmt::format("{} — planner {}, seed {}",
                            plan.problem.empty() ? problem.name : plan.problem,
                            plan.planner.empty() ? "?" : plan.planner, plan.seed);
  scene.friction_half_angle = std::atan(options.contact.mu);
  const WrenchScale scale = WrenchScale::FromObject(problem.object);
  scene.rho = scale.rho;

  // Segments between consecutive waypoints and their play times.
  struct Segment {
    int step;
    int waypoint;  // the segment runs from this waypoint to the next
    double begin;
    double duration;
  };
  std::vector<Segment> segments;
  double total = 0.0;
  for (std::size_t s = 0; s < plan.steps.size(); ++s) {
    const auto& wps = plan.steps[s].waypoints;
    for (std::size_t w = 0; w + 1 < wps.size(); ++w) {
      const double d = SegmentDuration(wps[w], wps[w + 1], options);
      segments.push_back({static_cast<int>(s), static_cast<int>(w), total, d});
      total += d;
    }
  }
  if (!(total > 0.0)) {
    // A plan that does not move at all: one second per segment, so it still plays.
    total = 0.0;
    for (Segment& seg : segments) {
      seg.begin = total;
      seg.duration = 1.0;
      total += 1.0;
    }
  }
  scene.duration = total;

  scene.steps.resize(plan.steps.size());
  for (std::size_t s = 0; s < plan.steps.size(); ++s) {
    scene.steps[s].type = plan.steps[s].type;
    scene.steps[s].finger = plan.steps[s].finger;
    if (plan.steps[s].type == PlanStep::Type::kRegrasp) {
      const Eigen::Isometry3d& X_WO = plan.steps[s].waypoints.front().X_WO;
      scene.steps[s].p_W_from = X_WO * plan.steps[s].from.p_OS;
      scene.steps[s].p_W_to = X_WO * plan.steps[s].to.p_OS;
    }
    scene.steps[s].time_begin = total;
  }
  for (const Segment& seg : segments) {
    ViewerStep& step = scene.steps[seg.step];
    step.time_begin = std::min(step.time_begin, seg.begin);
    step.time_end = std::max(step.time_end, seg.begin + seg.duration);
  }

  // Frames uniform in play time; the last one exactly at the plan's end.
  const double wanted = std::ceil(total * options.frame_rate) + 1.0;
  const int num_frames =
      static_cast<int>(std::clamp(wanted, 2.0, static_cast<double>(options.max_frames)));
  scene.frames.resize(num_frames);
  FingerData data;
  std::size_t seg_index = 0;
  for (int i = 0; i < num_frames; ++i) {
    const double t = (i + 1 == num_frames) ? total : total * i / (num_frames - 1);
    // The segment holding t: the first one that ends after t (a frame on a boundary starts
    // the next segment; zero-length segments are passed over); the last frame ends the last.
    const bool last = i + 1 == num_frames;
    while (seg_index + 1 < segments.size() &&
           (last || segments[seg_index].begin + segments[seg_index].duration <= t)) {
      ++seg_index;
    }
    const Segment& seg = segments[seg_index];
    const double s = last ? 1.0
                          : seg.duration > 0.0
                                ? std::clamp((t - seg.begin) / seg.duration, 0.0, 1.0)
                                : 0.0;
    const PlanStep& step = plan.steps[seg.step];
    const PlanWaypoint& a = step.waypoints[seg.waypoint];
    const PlanWaypoint& b = step.waypoints[seg.waypoint + 1];

    ViewerFrame& frame = scene.frames[i];
    frame.time = t;
    frame.step = seg.step;
    frame.X_WO = InterpolatePose(a.X_WO, b.X_WO, s);
    frame.X_WL.resize(num_fingers);
    frame.p_WT.resize(num_fingers);
    for (int f = 0; f < num_fingers; ++f) {
      const FingerJointVector q = (1.0 - s) * a.q[f] + s * b.q[f];
      UpdateFingerKinematics(hand, f, q, &data);
      frame.X_WL[f].assign(data.X_WL.begin(), data.X_WL.begin() + hand.finger(f).num_links());
      frame.p_WT[f] = data.p_WT;
    }
    for (int f = 0; f < num_fingers; ++f) {
      const auto& contact = step.contacts[f];
      if (!contact) continue;
      frame.contacts.push_back(
          {f, frame.X_WO * contact->p_OS, -(frame.X_WO.linear() * contact->n_O).normalized()});
    }
    ViewerStep& vstep = scene.steps[seg.step];
    if (vstep.first_frame < 0) vstep.first_frame = i;
    vstep.last_frame = i;
  }

  // eps_L1 per step, at evenly spaced steps when there are too many.
  const int num_steps = static_cast<int>(plan.steps.size());
  const int evaluations = std::min(num_steps, options.max_quality_steps);
  for (int k = 0; k < evaluations; ++k) {
    const int s = evaluations == 1
                      ? 0
                      : static_cast<int>(std::lround(static_cast<double>(k) * (num_steps - 1) /
                                                     (evaluations - 1)));
    if (scene.steps[s].eps_l1) continue;
    scene.steps[s].eps_l1 = StepEpsL1(problem, plan.steps[s], options, scale);
  }
  return scene;
}

std::string PlanSceneToJson(const Problem& problem, const PlanScene& scene) {
  const HandModel& hand = problem.hand;
  json root;
  root["format"] = "dexplan-viewer";
  root["version"] = 1;
  root["title"] = scene.title;
  root["problem"] = problem.name;
  root["hand"] = hand.name();
  root["duration"] = scene.duration;
  root["friction_half_angle"] = scene.friction_half_angle;
  root["rho"] = scene.rho;

  const TriangleMesh& mesh = problem.object.mesh();
  json vertices = json::array();
  for (const Eigen::Vector3d& v : mesh.vertices) {
    for (int k = 0; k < 3; ++k) vertices.push_back(Round6(v[k]));
  }
  json triangles = json::array();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) triangles.push_back(t[k]);
  }
  const Eigen::Vector3d size = problem.object.bbox_max() - problem.object.bbox_min();
  root["object"] = {{"name", problem.object.name()},
                    {"vertices", std::move(vertices)},
                    {"triangles", std::move(triangles)},
                    {"size", size.norm()}};
  root["palm"] = {{"X_WB", Pose(hand.X_WH() * hand.palm().X_HBox)},
                  {"size", Vec(hand.palm().size)}};
  json fingers = json::array();
  for (const FingerModel& finger : hand.fingers()) {
    json capsules = json::array();
    for (const Capsule& c : finger.capsules) {
      capsules.push_back(
          {{"link", c.link}, {"a", Vec(c.p_La)}, {"b", Vec(c.p_Lb)}, {"radius", Round6(c.radius)}});
    }
    fingers.push_back({{"name", finger.name},
                       {"joints", finger.num_links()},
                       {"p_LT", Vec(finger.p_LT)},
                       {"capsules", std::move(capsules)}});
  }
  root["fingers"] = std::move(fingers);

  json steps = json::array();
  for (const ViewerStep& step : scene.steps) {
    json s = {{"type", std::string(ToString(step.type))},
              {"finger", step.finger >= 0 ? json(hand.finger(step.finger).name) : json(nullptr)},
              {"time_begin", step.time_begin},
              {"time_end", step.time_end},
              {"first_frame", step.first_frame},
              {"last_frame", step.last_frame},
              {"eps_l1", step.eps_l1 ? json(*step.eps_l1) : json(nullptr)}};
    if (step.type == PlanStep::Type::kRegrasp) {
      s["from"] = Vec(step.p_W_from);
      s["to"] = Vec(step.p_W_to);
    }
    steps.push_back(std::move(s));
  }
  root["steps"] = std::move(steps);

  json frames = json::array();
  for (const ViewerFrame& frame : scene.frames) {
    json links = json::array();
    for (const auto& finger_links : frame.X_WL) {
      json flat = json::array();
      for (const Eigen::Isometry3d& X : finger_links) AppendPose(X, &flat);
      links.push_back(std::move(flat));
    }
    json tips = json::array();
    for (const Eigen::Vector3d& p : frame.p_WT) tips.push_back(Vec(p));
    json contacts = json::array();
    for (const ViewerContact& c : frame.contacts) {
      contacts.push_back({c.finger, Round6(c.p_WC.x()), Round6(c.p_WC.y()), Round6(c.p_WC.z()),
                          Round6(c.n_W.x()), Round6(c.n_W.y()), Round6(c.n_W.z())});
    }
    frames.push_back({{"t", Round6(frame.time)},
                      {"step", frame.step},
                      {"X_WO", Pose(frame.X_WO)},
                      {"links", std::move(links)},
                      {"tips", std::move(tips)},
                      {"contacts", std::move(contacts)}});
  }
  root["frames"] = std::move(frames);
  return root.dump();
}

std::string PlanSceneToHtml(const Problem& problem, const PlanScene& scene) {
  using internal::EmbeddedWebFile;
  // JSON inside <script>: "<" as \u003c keeps every "</script" and "<!--" out of it.
  std::string scene_json = PlanSceneToJson(problem, scene);
  std::string escaped_json;
  escaped_json.reserve(scene_json.size());
  for (char c : scene_json) {
    if (c == '<') {
      escaped_json += "\\u003c";
    } else {
      escaped_json += c;
    }
  }
  // three.module.js imports './three.core.js', which cannot resolve from a blob: URL; the
  // page's import map gives the bare name 'three/core' instead.
  const std::map<std::string, std::string, std::less<>> values = {
      {"TITLE", HtmlEscape(scene.title)},
      {"CSS", EmbeddedWebFile("viewer.css")},
      {"SCENE", escaped_json},
      {"THREE_CORE", EscapeScriptText(EmbeddedWebFile("three.core.js"))},
      {"THREE_MODULE", EscapeScriptText(ReplaceImport(EmbeddedWebFile("three.module.js"),
                                                      "./three.core.js", "three/core"))},
      {"ORBIT_CONTROLS", EscapeScriptText(EmbeddedWebFile("OrbitControls.js"))},
      {"VIEWER_JS", EscapeScriptText(EmbeddedWebFile("viewer.js"))},
  };
  const std::string page = EmbeddedWebFile("viewer.html");
  DEXPLAN_DEMAND(!page.empty());
  std::string html;
  std::size_t size = page.size();
  for (const auto& [key, value] : values) size += value.size();
  html.reserve(size);
  constexpr std::string_view kOpen = "{{DEXPLAN_";
  std::size_t pos = 0;
  while (true) {
    const std::size_t open = page.find(kOpen, pos);
    if (open == std::string::npos) break;
    const std::size_t close = page.find("}}", open);
    DEXPLAN_DEMAND(close != std::string::npos);
    const std::string_view key(page.data() + open + kOpen.size(), close - open - kOpen.size());
    const auto it = values.find(key);
    DEXPLAN_DEMAND(it != values.end());
    html.append(page, pos, open - pos);
    html += it->second;
    pos = close + 2;
  }
  html.append(page, pos, std::string::npos);
  return html;
}

void WritePlanScene(const Problem& problem, const PlanScene& scene,
                    const std::filesystem::path& file) {
  const std::string html = PlanSceneToHtml(problem, scene);
  std::ofstream out(file, std::ios::binary);
  if (!out) throw InputError(fmt::format("{}: cannot open for writing", file.string()));
  out << html;
  out.close();
  if (!out) throw InputError(fmt::format("{}: cannot write", file.string()));
}

PlanScene WritePlanHtml(const Problem& problem, const Plan& plan, const ViewerOptions& options,
                        const std::filesystem::path& file) {
  PlanScene scene = BuildPlanScene(problem, plan, options);
  WritePlanScene(problem, scene, file);
  return scene;
}

}  // namespace dexplan
