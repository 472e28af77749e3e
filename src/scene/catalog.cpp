#include "scene/catalog.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "core/file.h"
#include "core/text.h"
#include "expr/tape.h"
#include "scene/object_reader.h"
#include "scene/material_reader.h"
#include "scene/toml_reader.h"

#ifndef ZS_CATALOG_DIR
#define ZS_CATALOG_DIR "surfaces"
#endif

// An entry file is read like a scene file: every known key first (type and range errors at the
// value), then unknown keys are rejected with a "did you mean", then the combinations.

namespace zs {

namespace {

namespace fs = std::filesystem;

/// An id is a file stem: letters, digits, '_' and '-' only, so it cannot leave the directory.
bool plausible_id(const std::string& id) {
  if (id.empty()) return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

std::string required_string(TableReader& reader, std::string_view key) {
  auto value = reader.string(key);
  if (!value) fail(reader.loc(), fmt::format("the catalog entry has no '{}'", key));
  if (value->value.empty()) fail(value->loc, fmt::format("'{}' is empty", key));
  return value->value;
}

glm::dvec3 colour(const Vec3Value& value, std::string_view key) {
  for (int i = 0; i < 3; ++i)
    if (value.value[i] < 0 || value.value[i] > kMaxSceneQuantity)
      fail(value.component_locs[static_cast<size_t>(i)],
           value.value[i] < 0
               ? fmt::format("{} components must not be negative, got {}", key, value.value[i])
               : fmt::format("{} components must be at most {:.0e}, got {}", key,
                             kMaxSceneQuantity, value.value[i]));
  return value.value;
}

/// `name = { default = d, min = lo, max = hi }` with lo ≤ d ≤ hi and lo < hi.
CatalogParam read_param(const TomlDocument& doc, const std::string& name, const toml::node& node) {
  if (!node.is_table())
    fail(doc.loc(node), fmt::format("expected {{ default = …, min = …, max = … }} for parameter "
                                    "'{}', got {}",
                                    name, type_name(node)));
  TableReader reader(doc, *node.as_table(), fmt::format("parameter '{}'", name));
  const auto value = reader.number("default");
  const auto lo = reader.number("min");
  const auto hi = reader.number("max");
  reader.reject_unknown();
  for (const char* key : {"default", "min", "max"})
    if (!reader.table().contains(key))
      fail(reader.loc(), fmt::format("parameter '{}' needs '{}' (write {{ default = …, min = …, "
                                     "max = … }})",
                                     name, key));
  if (!(lo->value < hi->value))
    fail(lo->loc,
         fmt::format("parameter '{}': min {} must be below max {}", name, lo->value, hi->value));
  if (value->value < lo->value || value->value > hi->value)
    fail(value->loc, fmt::format("parameter '{}': default {} is outside [{}, {}]", name,
                                 value->value, lo->value, hi->value));
  return CatalogParam{value->value, lo->value, hi->value, value->loc};
}

/// [material]: the keys of every material (scene/material_reader), and `back` — the diffuse
/// colour seen from inside (the rest as outside).
void read_entry_material(const TomlDocument& doc, const toml::table& table, CatalogEntry& entry) {
  TableReader reader(doc, table, "[material]");
  MaterialDesc front;
  front.name = "surface:" + entry.id;
  front.loc = reader.loc();
  read_material_keys(reader, front);
  const auto back = reader.vec3("back");
  reader.reject_unknown();
  if (back) {
    MaterialDesc inside = front;
    inside.name = front.name + ":back";
    inside.diffuse = colour(*back, "back");
    inside.diffuse_texture.reset();
    inside.loc = back->loc;
    front.back = Located<std::string>{inside.name, back->loc};
    entry.back_material = inside;
  }
  entry.material = front;
}

/// Whether a compiled value is a constant (x, y, z folded away or never there).
bool is_constant(const expr::Tape& tape) {
  const auto& program = tape.program();
  return program.code()[program.result()].op == expr::Op::CONST;
}

CatalogEntry parse_entry(std::string_view text, const std::string& path, const std::string& id) {
  const TomlDocument doc(text, path);
  TableReader reader(doc, doc.root(), "the catalog entry");
  CatalogEntry entry;
  entry.id = id;
  entry.path = path;
  entry.name = required_string(reader, "name");
  const toml::node* equation = reader.get("equation");
  if (const auto degree = reader.integer("degree")) {
    if (degree->value < -1 || degree->value > 1000)
      fail(degree->loc,
           fmt::format("degree must be -1 (not a polynomial) or 0…1000, got {}", degree->value));
    if (degree->value >= 0) entry.degree = static_cast<int>(degree->value);
  }
  if (const toml::node* clipped = reader.get("clipped")) {
    if (!clipped->is_boolean())
      fail(doc.loc(*clipped),
           fmt::format("expected true or false for 'clipped', got {}", type_name(*clipped)));
    entry.clipped = clipped->as_boolean()->get();
  }
  entry.description = required_string(reader, "description");
  while (!entry.description.empty() && entry.description.back() == '\n')
    entry.description.pop_back();
  entry.source = required_string(reader, "source");
  if (const toml::table* params = reader.table("params")) {
    for (const auto& [key, value] : entries_in_file_order(doc, *params)) {
      const std::string name(key->str());
      if (expr::is_reserved_name(name))
        fail(doc.loc(*key), fmt::format("parameter name '{}' is reserved (a variable, constant "
                                        "or function of the equation language)",
                                        name));
      entry.params.emplace(name, read_param(doc, name, *value));
    }
  }
  if (const toml::table* derived = reader.table("derived")) {
    for (const auto& [key, value] : entries_in_file_order(doc, *derived)) {
      const std::string name(key->str());
      if (expr::is_reserved_name(name))
        fail(doc.loc(*key), fmt::format("derived name '{}' is reserved (a variable, constant or "
                                        "function of the equation language)",
                                        name));
      if (entry.params.count(name) != 0)
        fail(doc.loc(*key), fmt::format("'{}' is both a parameter and a derived value", name));
      read_string(doc, *value, fmt::format("derived value '{}'", name));
      entry.derived.emplace_back(
          name, Located<std::string>{value->as_string()->get(), doc.string_contents_loc(*value)});
    }
  }
  const toml::node* bounds = reader.get("bounds");
  if (bounds != nullptr) entry.bounds = read_bounds(doc, *bounds);
  if (const toml::table* camera = reader.table("camera")) entry.camera = read_camera(doc, *camera);
  if (const toml::table* material = reader.table("material"))
    read_entry_material(doc, *material, entry);
  reader.reject_unknown();

  if (equation == nullptr) fail(reader.loc(), "the catalog entry has no 'equation'");
  entry.equation.value = read_string(doc, *equation, "'equation'").value;
  entry.equation.loc = doc.string_contents_loc(*equation);
  if (bounds == nullptr)
    fail(reader.loc(),
         "the catalog entry has no bounds: add bounds = { sphere = R } or "
         "{ box = [[x, y, z], [x, y, z]] }");
  // The defaults must give every derived value; the equation itself is compiled by the scene.
  resolve_params(entry, {});
  return entry;
}

}  // namespace

namespace {
/// Set once by the program (app/tuning) before any scene is read, or by a test.
std::string& chosen_catalog_dir() {
  static std::string dir;
  return dir;
}
}  // namespace

void set_catalog_dir(std::string dir) { chosen_catalog_dir() = std::move(dir); }

std::string catalog_dir() {
  const std::string& dir = chosen_catalog_dir();
  return dir.empty() ? ZS_CATALOG_DIR : dir;
}

std::vector<std::string> catalog_ids() {
  std::vector<std::string> ids;
  std::error_code error;
  for (fs::directory_iterator it(catalog_dir(), error), end; !error && it != end;
       it.increment(error)) {
    const fs::path& p = it->path();
    if (p.extension() == ".toml" && it->is_regular_file(error) && plausible_id(p.stem().string()))
      ids.push_back(p.stem().string());
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

CatalogEntry parse_catalog_entry(std::string_view text, const std::string& path,
                                 const std::string& id) {
  try {
    return parse_entry(text, path, id);
  } catch (Error& error) {
    // The offending line of the entry with a caret, as for scene files.
    if (error.excerpt().empty() && error.loc().file == path && error.loc().line > 0) {
      std::string line = source_line(text, error.loc().line);
      if (!line.empty()) error.with_excerpt(std::move(line), error.loc().column);
    }
    throw;
  }
}

CatalogEntry load_catalog_entry(const std::string& id, const SourceLoc& where) {
  const std::string dir = catalog_dir();
  std::error_code error;
  if (!fs::is_directory(dir, error))
    fail(where, fmt::format("cannot read the surface catalog '{}': no such directory (set "
                            "ZS_CATALOG_DIR or --tune catalog_dir= to the surfaces/ folder)",
                            dir));
  const fs::path path = fs::path(dir) / (id + ".toml");
  if (!plausible_id(id) || !fs::is_regular_file(path, error)) {
    const auto ids = catalog_ids();
    const std::string hint = did_you_mean(id, ids);
    if (!hint.empty()) fail(where, fmt::format("unknown surface '{}'{}", id, hint));
    fail(where, fmt::format("unknown surface '{}': the catalog ({}) has {} entries, none of that "
                            "name",
                            id, dir, ids.size()));
  }
  const std::string text = read_file(path.string());
  return parse_catalog_entry(text, path.string(), id);
}

std::map<std::string, Located<double>> resolve_located_params(
    const CatalogEntry& entry, const std::map<std::string, Located<double>>& overrides) {
  std::map<std::string, Located<double>> out;
  for (const auto& [name, param] : entry.params)
    out[name] = Located<double>{param.default_value, param.loc};
  for (const auto& [name, value] : overrides) {
    const auto derived = std::find_if(entry.derived.begin(), entry.derived.end(),
                                      [&key = name](const auto& d) { return d.first == key; });
    if (derived != entry.derived.end())
      fail(value.loc, fmt::format("'{}' of surface '{}' is derived from its parameters ({} = {}); "
                                  "set those instead",
                                  name, entry.id, name, derived->second.value));
    const auto it = entry.params.find(name);
    if (it == entry.params.end()) {
      if (entry.params.empty())
        fail(value.loc,
             fmt::format("surface '{}' has no parameters, so '{}' cannot be set", entry.id, name));
      std::vector<std::string> names;
      for (const auto& [known, param] : entry.params) names.push_back(known);
      fail(value.loc, fmt::format("surface '{}' has no parameter '{}'{}", entry.id, name,
                                  did_you_mean(name, names)));
    }
    const CatalogParam& spec = it->second;
    if (!(value.value >= spec.min && value.value <= spec.max))
      fail(value.loc, fmt::format("parameter '{}' of surface '{}' must be in [{}, {}], got {}",
                                  name, entry.id, spec.min, spec.max, value.value));
    out[name] = value;
  }

  expr::Params values;
  for (const auto& [name, value] : out) values[name] = value.value;
  for (const auto& [name, expression] : entry.derived) {
    const expr::Tape tape = expr::compile(expression.value, expression.loc, values);
    if (!is_constant(tape))
      fail(expression.loc, fmt::format("derived value '{}' depends on x, y or z: it may use only "
                                       "the parameters and earlier derived values",
                                       name));
    const double value = tape.eval(0.0, 0.0, 0.0);
    if (!std::isfinite(value)) {
      std::string given;
      for (const auto& [param, v] : out)
        if (entry.params.count(param) != 0)
          given += fmt::format("{}{} = {}", given.empty() ? "" : ", ", param, v.value);
      fail(expression.loc, fmt::format("derived value '{}' of surface '{}' is {} for {}", name,
                                       entry.id, value, given.empty() ? "no parameters" : given));
    }
    values[name] = value;
    out[name] = Located<double>{value, expression.loc};
  }
  return out;
}

expr::Params resolve_params(const CatalogEntry& entry,
                            const std::map<std::string, Located<double>>& overrides) {
  expr::Params params;
  for (const auto& [name, value] : resolve_located_params(entry, overrides))
    params[name] = value.value;
  return params;
}

}  // namespace zs
