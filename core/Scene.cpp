#include "core/Scene.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "core/FatigueMaterial.hpp"
#include "core/LinkLayout.hpp"

namespace flexlink {

namespace {

struct SectionProps {
  double area = 0;            // m^2, 0 = unknown
  double I = 0;               // m^4
  double fibre_distance = 0;  // m, 0 = unknown
};

SectionProps parse_section(const SceneNode& s) {
  s.allow({"I", "area", "fibre_distance", "circle", "rectangle"});
  SectionProps p;
  if (auto c = s.find("circle")) {
    if (s.has("rectangle") || s.has("I") || s.has("area"))
      s.fail("give either circle, rectangle, or I (with optional area)");
    c->allow({"diameter"});
    const double d = c->at("diameter").positive();
    p.area = std::numbers::pi * d * d / 4;
    p.I = std::numbers::pi * std::pow(d, 4) / 64;
    p.fibre_distance = d / 2;
  } else if (auto r = s.find("rectangle")) {
    if (s.has("I") || s.has("area")) s.fail("give either rectangle or I (with optional area)");
    r->allow({"width", "height"});
    const double b = r->at("width").positive();
    const double h = r->at("height").positive();
    p.area = b * h;
    p.I = b * h * h * h / 12;  // bending in the mechanism's plane: height is in-plane
    p.fibre_distance = h / 2;
  } else {
    p.I = s.at("I").positive();
    p.area = s.positive("area", 0);
  }
  if (s.has("fibre_distance")) p.fibre_distance = s.at("fibre_distance").positive();
  return p;
}

// mechanism.drive as DriveSpec: read leniently, every complaint about the drive's keys is the
// mechanism's (make_drive_law), which reads the same keys with the same rules.
void read_drive_keys(const SceneNode& drive, DriveSpec& d);
DriveSpec read_drive(const SceneNode& mechanism) {
  DriveSpec d;
  const auto drive = mechanism.is_map() ? mechanism.find("drive") : std::nullopt;
  if (!drive || !drive->is_map()) return d;
  d.node = drive;
  try {
    read_drive_keys(*drive, d);
  } catch (const InputError&) {
    // A value of the wrong type: the mechanism says so with its own message, when it reads the drive.
  }
  return d;
}

void read_drive_keys(const SceneNode& drive_node, DriveSpec& d) {
  const SceneNode* drive = &drive_node;
  if (drive->has("law")) {
    d.law_node = drive->at("law");
    d.law = d.law_node->text();
  }
  if (drive->has("theta0_deg")) d.theta0_deg = drive->at("theta0_deg").number();
  if (d.law != "constant_speed") return;
  if (drive->has("omega_rpm") && !drive->has("omega")) {
    d.omega_node = drive->at("omega_rpm");
    d.omega = d.omega_node->number() * 2 * std::numbers::pi / 60.0;
    d.omega_in_rpm = true;
  } else if (drive->has("omega")) {
    d.omega_node = drive->at("omega");
    d.omega = d.omega_node->number();
  }
}

// A scalar `auto` (a count the analysis chooses).
bool is_auto_word(const SceneNode& n) {
  try {
    return !n.is_map() && !n.is_sequence() && n.text() == "auto";
  } catch (const std::exception&) {
    return false;
  }
}

// |omega| (rad/s) of a constant-speed drive, for time given in revolutions; `asker` names the key
// that needs it.
double constant_drive_speed(const DriveSpec& drive, const SceneNode& asker,
                            const char* otherwise = "give time.end and time.steps otherwise") {
  if (drive.law != "constant_speed" || !drive.law_node)
    asker.fail(fmt::format("time in revolutions needs a constant-speed drive (mechanism.drive.law: constant_speed); {}",
                           otherwise));
  if (!drive.omega) {  // the reader's own error: a value that is not a number, or the missing key
    if (drive.node->has("omega_rpm")) drive.node->at("omega_rpm").number();
    drive.node->at("omega").number();
  }
  const double omega = *drive.omega;
  if (omega == 0) asker.fail("the drive does not turn (omega = 0): a revolution never ends");
  return std::abs(omega);
}

// The first character of `name` that cannot stand in a column name of the CSV files (a C0 or C1
// control character, DEL, or a byte that is not UTF-8), as "U+000A at character 3"; "" when none.
// A comma or a double quote can: the CSV writers quote such a name (RFC 4180).
std::string bad_name_character(const std::string& name) {
  std::size_t i = 0, index = 0;
  while (i < name.size()) {
    ++index;
    const auto b = static_cast<unsigned char>(name[i]);
    int extra = b < 0x80 ? 0 : (b >> 5) == 0x6 ? 1 : (b >> 4) == 0xe ? 2 : (b >> 3) == 0x1e ? 3 : -1;
    if (extra < 0 || i + static_cast<std::size_t>(extra) >= name.size())
      return fmt::format("the byte 0x{:02x} (not UTF-8) at character {}", b, index);
    unsigned cp = extra == 0 ? b : b & (0x3f >> extra);
    for (int k = 1; k <= extra; ++k) {
      const auto c = static_cast<unsigned char>(name[i + k]);
      if ((c >> 6) != 0x2) return fmt::format("the byte 0x{:02x} (not UTF-8) at character {}", b, index);
      cp = (cp << 6) | (c & 0x3f);
    }
    const bool overlong = (extra == 1 && cp < 0x80) || (extra == 2 && cp < 0x800) || (extra == 3 && cp < 0x10000);
    if (overlong || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff))
      return fmt::format("the byte 0x{:02x} (not UTF-8) at character {}", b, index);
    if (cp < 0x20 || (cp >= 0x7f && cp <= 0x9f) || cp == 0x2028 || cp == 0x2029)
      return fmt::format("the control character U+{:04X} at character {}", cp, index);
    i += static_cast<std::size_t>(extra) + 1;
  }
  return "";
}

// The names of the mechanism's links, joints, points and blocks become column names of the CSV
// files and keys of summary.json: an empty one, or one holding a control character (a newline
// would split the header line, a NUL end it), is refused where it is written.
void check_names(const SceneNode& mechanism) {
  if (!mechanism.is_map()) return;
  for (const char* section : {"links", "joints", "points", "blocks"}) {
    const auto named = mechanism.find(section);
    if (!named || !named->is_map()) continue;
    std::string what = section;
    what.pop_back();  // "link", "joint", ...
    for (const std::string& name : named->keys()) {
      if (name.empty() || name.find_first_not_of(" ") == std::string::npos)
        named->at(name).fail(fmt::format("a {} needs a name that is not empty or blank: the names head the columns "
                                         "of the CSV files",
                                         what));
      const std::string bad = bad_name_character(name);
      if (!bad.empty())
        named->at(name).fail(fmt::format("the {} name '{}' holds {}: names head the columns of the CSV files; use "
                                         "printable characters",
                                         what, printable(name, 60), bad));
    }
  }
}

// The layout's own checks (core/LinkLayout: file:line:col of the payload or segment), and the caps
// on the mass points or elements it makes: one per piece at least, a point per payload inside.
void check_layout(const SceneNode& l, const LinkSpec& spec, const std::string& form) {
  const LinkLayout layout(spec);
  const bool fe = form == "hermite_fe";
  long count = 0;
  for (int k : layout.distribute(fe ? spec.elements : spec.mass_points)) count += k;
  if (!fe)
    for (int b = 1; b < layout.pieces(); ++b) count += layout.payload_at_break(b) >= 0 ? 1 : 0;
  const long cap = fe ? kMaxFiniteElements : form == "moment" ? kMaxMassPointsMomentForm : kMaxMassPointsLoadForm;
  if (count > cap)
    l.fail(fmt::format("with its segments and payloads the link has {} {}; at most {} per link{}", count,
                       fe ? "elements" : "mass points", cap, fe ? "" : fmt::format(" in the {} form", form)));
}

// A link's `payloads: [{at, mass, inertia}, ...]`.
std::vector<Payload> parse_payloads(const SceneNode& link, double length) {
  std::vector<Payload> out;
  const auto list = link.find("payloads");
  if (!list) return out;
  for (const SceneNode& item : list->items()) {
    item.allow({"at", "mass", "inertia"});
    Payload p;
    p.where = item.where();
    const SceneNode at = item.at("at");
    p.at = at.non_negative();
    if (p.at > length)
      at.fail(fmt::format("a payload at {} m is off the link: 'at' is measured from the start hinge along the chord, "
                          "0 to {} m",
                          p.at, length));
    p.mass = item.at("mass").positive();
    p.inertia = item.non_negative("inertia", 0);
    out.push_back(p);
  }
  return out;
}

// A flexible link's `segments: [{length, section, material, mass}, ...]`: each segment's section and
// material default to the link's, then the mechanism's; its mass to density * area * length.
void parse_segments(const SceneNode& mechanism, const SceneNode& l, bool fe, LinkSpec& spec) {
  const SceneNode list = l.at("segments");
  if (l.has("mass"))
    l.at("mass").fail("with segments, each segment's mass is its own 'mass' or density x area x length: remove the "
                      "link's mass");
  const std::vector<SceneNode> items = list.items();
  if (items.empty()) list.fail("expected at least one segment {length, section, material}");
  std::optional<SceneNode> link_material = l.find("material"), link_section = l.find("section");
  if (!link_material) link_material = mechanism.find("material");
  if (!link_section) link_section = mechanism.find("section");
  double total = 0;
  spec.mass = 0;
  for (const SceneNode& item : items) {
    item.allow({"length", "section", "material", "mass"});
    LinkSegment g;
    g.where = item.where();
    g.length = item.at("length").positive();
    total += g.length;
    auto material = item.find("material");
    if (!material) material = link_material;
    if (!material) item.fail("no material: give one for the segment, the link or the mechanism");
    check_material_keys(*material);
    g.E = material->at("E").positive();
    const double density = material->positive("density", 0);
    auto section = item.find("section");
    if (!section) section = link_section;
    if (!section) item.fail("no section: give one for the segment, the link or the mechanism");
    const SectionProps sec = parse_section(*section);
    if (fe && !(sec.area > 0))
      section->fail("element hermite_fe needs the section's area (axial stiffness EA): give area, circle or rectangle");
    g.I = sec.I;
    g.area = sec.area;
    g.fibre_distance = sec.fibre_distance;
    if (item.has("mass")) {
      g.mass = item.at("mass").positive();
    } else {
      if (density == 0 || sec.area == 0)
        item.fail("no mass: give the segment's mass, or a material density with a section that has an area");
      g.mass = density * sec.area * g.length;
    }
    spec.mass += g.mass;
    spec.segments.push_back(g);
  }
  if (!(std::abs(total - spec.length) <= LinkLayout::kSamePoint * spec.length))
    list.fail(fmt::format("the segments' lengths sum to {} m, but the link is {} m long: they must add up to its length",
                          total, spec.length));
  const LinkSegment& first = spec.segments.front();
  spec.E = first.E, spec.I = first.I, spec.area = first.area, spec.fibre_distance = first.fibre_distance;
}

}  // namespace

LinkSpec parse_link(const SceneNode& mechanism, const std::string& name, const std::string& form,
                    const std::vector<std::string>& extra_keys) {
  const SceneNode links = mechanism.at("links");
  const SceneNode l = links.at(name);
  const bool fe = form == "hermite_fe";
  std::vector<std::string> keys{"length", "mass", fe ? "elements" : "mass_points", "rigid", "material", "section",
                                "payloads", "segments"};
  keys.insert(keys.end(), extra_keys.begin(), extra_keys.end());
  l.allow(keys);
  LinkSpec spec;
  spec.name = name;
  spec.where = l.where();
  spec.length = l.at("length").positive();
  spec.rigid = l.boolean("rigid", false);
  if (spec.rigid && l.has("mass_points"))
    l.at("mass_points").fail("a rigid link has no elastic degrees of freedom: remove mass_points or rigid");
  if (spec.rigid && l.has("elements"))
    l.at("elements").fail("a rigid link has no elastic degrees of freedom: remove elements or rigid");
  if (fe && !spec.rigid) {
    const SceneNode k = l.at("elements");
    spec.elements = static_cast<int>(k.integer(1, kMaxFiniteElements));
  }
  if (!spec.rigid && !fe) {
    const SceneNode points = l.at("mass_points");
    const long n = points.integer(1, 2000000000L);
    const bool moment = form == "moment";
    const long cap = moment ? kMaxMassPointsMomentForm : kMaxMassPointsLoadForm;
    if (n > cap) {
      const double bytes =
          moment ? 140.0 * static_cast<double>(n) * static_cast<double>(n) : 600.0 * static_cast<double>(n);
      points.fail(fmt::format("{} mass points would need about {:.3g} GB of memory in the {} form; at most {} "
                              "per link{}",
                              n, bytes * 1e-9, form, cap, moment ? " (the load form allows more)" : ""));
    }
    spec.mass_points = static_cast<int>(n);
  }
  spec.payloads = parse_payloads(l, spec.length);
  if (spec.rigid && l.has("segments"))
    l.at("segments").fail("a rigid link carries its mass as a uniform rod: segments are for flexible links; give its "
                          "mass, and payloads for what it carries");
  if (!spec.rigid && l.has("segments")) {
    parse_segments(mechanism, l, fe, spec);
    check_layout(l, spec, form);  // a payload too close to a boundary, a segment too short: file:line:col
    return spec;
  }
  if (spec.rigid && l.has("mass")) {  // nothing else is needed, but what is given is checked
    spec.mass = l.at("mass").positive();
    if (auto m = l.find("material")) check_material_keys(*m);
    if (auto sec = l.find("section")) parse_section(*sec);
    return spec;
  }

  auto material_node = l.find("material");
  if (!material_node) material_node = mechanism.find("material");
  if (!material_node) l.fail("no material: give mechanism.material or a material for this link");
  check_material_keys(*material_node);  // E, density and the fatigue keys (core/FatigueMaterial)
  const double E = spec.rigid ? material_node->positive("E", 0) : material_node->at("E").positive();
  const double density = material_node->positive("density", 0);

  auto section_node = l.find("section");
  if (!section_node) section_node = mechanism.find("section");
  if (!section_node) l.fail("no section: give mechanism.section or a section for this link");
  const SectionProps sec = parse_section(*section_node);
  if (!spec.rigid) {
    spec.E = E;
    spec.I = sec.I;
    spec.fibre_distance = sec.fibre_distance;
    spec.area = sec.area;
    if (fe && !(sec.area > 0))
      section_node->fail("element hermite_fe needs the section's area (axial stiffness EA): give area, circle or rectangle");
  }

  if (l.has("mass")) {
    spec.mass = l.at("mass").positive();
  } else {
    if (density == 0 || sec.area == 0)
      l.fail("no mass: give mass, or material.density with a section that has an area");
    spec.mass = density * sec.area * spec.length;
  }
  if (!spec.rigid && !spec.payloads.empty()) check_layout(l, spec, form);  // payloads too close: file:line:col
  return spec;
}

Scene load_scene(const std::string& file, const std::vector<std::string>& overrides) {
  return load_scene(load_scene_tree(file, overrides), file);
}

Scene load_scene(const SceneNode& root, const std::string& file) {
  root.allow({"schema", "mechanism", "model", "damping", "time", "integrator", "solver", "output", "gravity",
              "fatigue", "accuracy"});  // accuracy: read by analyses/Accuracy (steady, sweep)
  fatigue_mean_stress(root);  // checks the fatigue map (core/FatigueMaterial)
  const long schema = root.at("schema").integer(1, 1000);
  if (schema != 1) root.at("schema").fail("this flexlink reads schema 1");

  Scene s{.file = file,
          .name = std::filesystem::path(file).stem().string(),
          .root = root,
          .mechanism = root.at("mechanism"),
          .integrator = root.find("integrator"),
          .drive = {},
          .model = {},
          .damping = {},
          .output = {}};
  if (!s.mechanism.is_map()) s.mechanism.fail("expected a map with a 'type'");
  check_names(s.mechanism);
  s.drive = read_drive(s.mechanism);

  if (auto m = root.find("model")) {
    m->allow({"form", "coriolis", "initial_acceleration", "torque_coupling", "geometric_stiffness", "element",
              "mass", "crank_root"});
    s.model.geometric_stiffness = m->boolean("geometric_stiffness", true);
    s.model.form = m->choice("form", "load", {"load", "moment"});
    s.model.element = m->choice("element", "lumped_fd", {"lumped_fd", "hermite_fe"});
    s.model.mass = m->choice("mass", "consistent", {"consistent", "lumped"});
    s.model.crank_root = m->choice("crank_root", "clamped", {"clamped", "pinned"});
    if (s.model.element != "hermite_fe")
      for (const char* key : {"mass", "crank_root"})
        if (m->has(key)) m->at(key).fail(std::string(key) + " applies to element: hermite_fe only");
    if (s.model.element == "hermite_fe" && m->has("form") && s.model.form == "moment")
      m->at("form").fail("form: moment is the lumped_fd link's seed form; hermite_fe has none");
    s.model.initial_acceleration =
        m->choice("initial_acceleration", "consistent", {"consistent", "zero"});
    if (m->boolean("coriolis", false))
      m->at("coriolis").fail(
          "the Coriolis force 2*m*omega*dv/dt acts along the link's chord; with rigid-reaction "
          "coupling it enters the bending equations only multiplied by a deflection (second "
          "order, dropped by the linearisation) or through the drive torque (elastic torque "
          "coupling, refused), so it has no first-order effect; set coriolis: false");
    if (m->choice("torque_coupling", "rigid", {"rigid", "elastic"}) == "elastic")
      m->at("torque_coupling").fail(
          "elastic torque coupling is refused: with the crank's chord prescribed by the drive, "
          "feeding the coupler's and rocker's elastic inertia back into the drive torque makes "
          "the mass matrix singular (a torque-free, chord-prescribed crank is ill-posed); use "
          "torque_coupling: rigid");
  }
  if (auto g = root.find("gravity")) {
    const std::vector<SceneNode> items = g->items();
    if (items.size() != 2) g->fail("expected [gx, gy] in m/s^2, e.g. [0, -9.81]");
    s.gravity = {items[0].number(), items[1].number()};
  }
  if (auto d = root.find("damping")) {
    d->allow({"rayleigh_mass", "rayleigh_stiffness"});
    s.damping.mass = d->non_negative("rayleigh_mass", 0);
    s.damping.stiffness = d->non_negative("rayleigh_stiffness", 0);
  }
  const SceneNode time = root.at("time");
  time.allow({"end", "steps", "revolutions", "steps_per_revolution"});
  if (time.has("revolutions") || time.has("steps_per_revolution")) {
    if (time.has("end") || time.has("steps"))
      time.fail("give either end and steps, or revolutions and steps_per_revolution");
    const SceneNode revolutions = time.at("revolutions");
    const double revs = revolutions.positive();
    const std::optional<SceneNode> per_node = time.find("steps_per_revolution");
    const double omega = constant_drive_speed(s.drive, revolutions);
    s.t_end = revs * 2 * std::numbers::pi / omega;
    // No count, or `auto`: `run` chooses the step for the accuracy target (analyses/RunAccuracy).
    s.steps_automatic = !per_node || is_auto_word(*per_node);
    const long per = s.steps_automatic ? 1 : per_node->integer(1, 2000000000L);
    const double steps = revs * static_cast<double>(per);
    if (std::abs(steps - std::round(steps)) > 1e-9 * steps)
      revolutions.fail(fmt::format("revolutions x steps_per_revolution = {} is not a whole number of steps", steps));
    if (std::round(steps) > 2e9) revolutions.fail("more than 2000000000 steps in all");
    s.steps = s.steps_automatic ? 0 : static_cast<long>(std::round(steps));
  } else {
    s.t_end = time.at("end").positive();
    const std::optional<SceneNode> steps = time.find("steps");
    s.steps_automatic = !steps || is_auto_word(*steps);
    s.steps = s.steps_automatic ? 0 : steps->integer(1, 2000000000L);
  }
  s.dt_ = s.steps > 0 ? s.t_end / static_cast<double>(s.steps) : 0.0;

  if (auto sol = root.find("solver")) {
    sol->allow({"type"});
    s.solver = sol->choice("type", "auto", {"auto", "banded", "cholmod", "umfpack", "sparse_lu", "dense"});
  }
  if (auto o = root.find("output")) {
    o->allow({"fields", "every", "links", "points", "report", "extremes_after"});  // report: read by output/Report
    s.output.links = o->find("links");
    s.output.points = o->find("points");
    if (auto f = o->find("fields")) {
      s.output.fields = f;
      s.output.deflection = s.output.moment = s.output.stress = s.output.reactions = false;
      for (const SceneNode& item : f->items()) {
        const std::string field = item.choice({"deflection", "moment", "stress", "reactions", "slope", "axial",
                                               "axial_stress", "combined", "hinges"});
        if (field == "deflection") s.output.deflection = true;
        if (field == "moment") s.output.moment = true;
        if (field == "stress") s.output.stress = true;
        if (field == "reactions") s.output.reactions = true;
        if (field == "slope") s.output.slope = true;
        if (field == "axial") s.output.axial = true;
        if (field == "axial_stress") s.output.axial_stress = true;
        if (field == "combined") s.output.combined = true;
        if (field == "hinges") s.output.hinges = true;
      }
    }
    s.output.every = o->integer("every", 1, 1, 2000000000L);
    if (auto after = o->find("extremes_after")) {
      double t = 0;
      if (after->is_map()) {
        after->allow({"revolutions"});
        const SceneNode revolutions = after->at("revolutions");
        const double revs = revolutions.non_negative();
        t = revs * 2 * std::numbers::pi /
            constant_drive_speed(s.drive, revolutions, "give output.extremes_after in seconds otherwise");
      } else {
        t = after->non_negative();
      }
      if (t >= s.t_end)
        after->fail(fmt::format("the settled extremes would start at t = {} s, not before the end of the run "
                                "(t = {} s)", t, s.t_end));
      s.output.extremes_after = t;
    }
  }
  return s;
}

}  // namespace flexlink
