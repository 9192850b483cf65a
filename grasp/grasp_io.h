// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "grasp/contact_model.h"
#include "grasp/quality.h"
#include "grasp/wrench.h"

namespace dexplan {

class ObjectModel;

/// A grasp to evaluate, as read from a contacts file or a CSV row (docs/quality.md).
struct GraspSpec {
  /// Contact points (m) and unit inward normals, in the object frame. When read for the
  /// object mode the normals are unset until AttachToObject().
  std::vector<PointContact> contacts;
  /// Contact model: `model` (pcwf, sfc, frictionless), `mu`, `edges`, `gamma`.
  ContactModelOptions model;
  /// Torque scale (m) and reference point, when given.
  std::optional<double> rho;
  std::optional<Eigen::Vector3d> center;
};

/// Where the contact normals of a contacts file come from.
enum class NormalSource {
  kFile,    ///< `normals` is required (k x 3, unit, pointing into the object)
  kObject,  ///< `normals` is not allowed: AttachToObject() takes them from the mesh
};

/// Parses a contact model name of the files: `pcwf` (point contact with friction), `sfc`
/// (soft finger contact), `frictionless`. Throws InputError naming `where` otherwise.
ContactType ParseContactModelName(std::string_view name, const std::string& where);
/// The file name of a contact type (`pcwf`, `sfc`, `frictionless`).
std::string_view ContactModelName(ContactType type);

/// A grasp as given, key by key (a contacts file's keys, a CSV row's columns, the Python
/// module's arguments), before the checks they share.
struct GraspInput {
  std::vector<Eigen::Vector3d> points;
  std::optional<std::vector<Eigen::Vector3d>> normals;
  std::optional<double> mu;
  std::optional<int> edges;
  std::optional<double> gamma;
  std::optional<double> rho;
  std::optional<Eigen::Vector3d> center;
  std::optional<std::string> model;
};

/// Names a key of the input for messages (`FILE:LINE: key` for YAML, `FILE: key` for JSON).
using GraspKeyWhere = std::function<std::string(const std::string& key)>;

/// Checks a GraspInput and returns its spec; every file format's reader ends here. Throws
/// InputError naming `where(key)`: no points, normals missing (kFile) or given (kObject),
/// normals of another count than the points, a zero normal or one not of unit length (to
/// 1e-3; accepted normals are renormalised), an unknown model, mu < 0, edges < 3, gamma
/// without the sfc model or < 0, rho <= 0.
GraspSpec MakeGraspSpec(const GraspInput& input, NormalSource normals,
                        const GraspKeyWhere& where);

/// Reads a contacts file: JSON (nlohmann-json) if its name ends in `.json`, YAML (ConfigNode)
/// otherwise. Keys: `points` (k x 3, m), `normals` (k x 3, unit, inward; see `normals`),
/// optional `mu` (default 0.8), `edges` (8), `model` (pcwf), `gamma` (0; only with sfc),
/// `rho` (m), `center` ([x, y, z], m). Throws InputError naming the file (and for YAML the
/// line) and the key: unknown keys, non-finite numbers, normals not of unit length (to 1e-3;
/// accepted normals are renormalised), zero normals, mu < 0, edges < 3, gamma < 0, points and
/// normals of different counts, no contacts.
GraspSpec LoadContactsFile(const std::filesystem::path& file, NormalSource normals);

/// Puts every contact of `spec` on the object surface: the point becomes the closest surface
/// point, the normal the inward normal of its face. Throws InputError `WHERE: points[i]:
/// contact i is D m from the surface of OBJECT (tolerance T m)` if a point is farther than
/// `tolerance` (m) from the surface.
void AttachToObject(const ObjectModel& object, double tolerance, const std::string& where,
                    GraspSpec* spec);

/// The wrench scale of a grasp: the given `center` and `rho`; else, with an object, its
/// reference point and rho (GraspIt!'s convention); else the origin of the contacts' frame
/// and the largest distance from the center to a contact point. Throws InputError naming
/// `where` if that distance is 0 (give rho).
WrenchScale ResolveWrenchScale(const GraspSpec& spec, const ObjectModel* object,
                               const std::string& where);

// ---- Batch CSV (docs/quality.md, "Batch mode") ----
//
// Input: a header line, then one grasp per line:
//   id,model,mu,edges,gamma,rho,cx,cy,cz,p1x,p1y,p1z,n1x,n1y,n1z,...,pKx,pKy,pKz,nKx,nKy,nKz
// The header names K >= 1 contact groups; a row fills 1..K groups (trailing groups empty or
// left out). `gamma` and `rho` may be empty (0 and the default scale). Blank lines and lines
// starting with '#' are skipped. Numbers only, no quoting: a plain split on commas reads the
// format exactly, so a general CSV library would add nothing but a dependency.

/// The CSV input header for `max_contacts` contact groups.
std::string GraspCsvHeader(int max_contacts);
/// Checks an input header and returns its K. Throws InputError `FILE:1: ...` otherwise.
int ParseGraspCsvHeader(std::string_view line, const std::string& file);

/// One parsed data row.
struct GraspCsvRow {
  int line = 0;     ///< 1-based line number in the file (the header is line 1)
  std::string id;   ///< the `id` field, copied to the output
  GraspSpec spec;
};

/// Parses a data line with at most `max_contacts` groups. Throws InputError
/// `FILE:LINE: COLUMN: expected ..., got '...'` on a bad row.
GraspCsvRow ParseGraspCsvRow(std::string_view line, int line_number, int max_contacts,
                             const std::string& file);

/// The id field of a data line (its text up to the first comma), for error rows.
std::string GraspCsvRowId(std::string_view line);

/// Output header: `row,id,status,force_closure,rank,d_star,eps_l1,eps_linf,volume,rho,message`.
std::string QualityCsvHeader();
/// An output line for a computed grasp (status `ok` or the solver status name; eps_linf
/// empty when not computed; message quoted).
std::string QualityCsvLine(int line, const std::string& id, const QualityResult& quality);
/// An output line for a row that failed (status `error`, numbers empty).
std::string QualityCsvErrorLine(int line, const std::string& id, const std::string& message);

}  // namespace dexplan
