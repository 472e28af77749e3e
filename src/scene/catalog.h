// scene/catalog: the named surfaces of surfaces/*.toml (docs/architecture.md §6) — one checked
// file per entry with its equation, parameters and ranges, derived values, bounds, camera and
// provenance.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/error.h"
#include "expr/expr.h"
#include "scene/scene_desc.h"

namespace zs {

/// A parameter of a catalog surface: its default and the range an override must stay in.
struct CatalogParam {
  double default_value = 0;
  double min = 0;
  double max = 0;
  SourceLoc loc;  ///< the `default` value in the entry file
};

/// One entry of the catalog, as read from surfaces/<id>.toml.
struct CatalogEntry {
  std::string id;                 ///< the file stem, what a scene writes as `surface = "<id>"`
  std::string name;               ///< for people: "Kummer quartic"
  Located<std::string> equation;  ///< loc points inside the quotes in the entry file
  std::optional<int> degree;      ///< the stated total degree; unset for non-polynomials
  std::map<std::string, CatalogParam> params;
  /// `[derived]` values in file order (a later one may use an earlier one): name → expression
  /// in the parameters, folded to a constant by resolve_params.
  std::vector<std::pair<std::string, Located<std::string>>> derived;
  BoundsDesc bounds;
  /// True when the bounds cut the surface (it is unbounded, or periodic, or meant to be cut);
  /// false promises that the whole real surface lies inside the bounds.
  bool clipped = false;
  std::optional<CameraDesc> camera;           ///< recommended view
  std::optional<MaterialDesc> material;       ///< front material; `back` names back_material
  std::optional<MaterialDesc> back_material;  ///< seen from inside, when the entry gives `back`
  std::string description;                    ///< two lines: what is special about it
  std::string source;  ///< where the equation comes from (paper, book, collection, URL)
  std::string path;    ///< the entry file
};

/// The catalog directory: the one set_catalog_dir chose, else the source tree's surfaces/.
std::string catalog_dir();
/// Makes `dir` the catalog directory for what follows ("" restores the source tree's); a
/// process-wide choice (the --tune catalog_dir switch), not for concurrent renders.
void set_catalog_dir(std::string dir);

/// The ids of every entry (the stems of <catalog_dir>/*.toml), sorted.
std::vector<std::string> catalog_ids();

/// Reads and checks surfaces/<id>.toml, including that its derived values resolve with the
/// default parameters. An unknown id is an input error at `where` with a "did you mean" among
/// the available ids; an error inside the entry points into the entry file.
CatalogEntry load_catalog_entry(const std::string& id, const SourceLoc& where);

/// Same for an entry's text already in memory; `path` is used in messages.
CatalogEntry parse_catalog_entry(std::string_view text, const std::string& path,
                                 const std::string& id);

/// The entry's parameters with `overrides` applied and range-checked (errors at the override),
/// then every derived value computed from them; each value keeps where it was written (the
/// override, the entry's default, or the derived expression).
std::map<std::string, Located<double>> resolve_located_params(
    const CatalogEntry& entry, const std::map<std::string, Located<double>>& overrides);

/// resolve_located_params without the locations: what expr::compile takes.
expr::Params resolve_params(const CatalogEntry& entry,
                            const std::map<std::string, Located<double>>& overrides = {});

}  // namespace zs
