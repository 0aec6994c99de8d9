#include "task_planner_server/scene_problem.hpp"

#include <functional>
#include <optional>

#include "stap_core/errors.hpp"
#include "stap_sim/predicates.hpp"

namespace task_planner_server {

namespace sim = stap::sim;
namespace symbolic = stap::symbolic;

namespace {

struct TypedObject {
  std::string name;
  int type = 0;
  bool constant = false;
};

// The domain's type for a scene object, or -1 when it has none (the object then takes no part: a goal that
// names it is refused by the parser as an unknown object).
int type_of(const symbolic::Domain& domain, const stap::SceneObject& object) {
  auto find = [&](const char* name) {
    const auto it = domain.type_index.find(name);
    return it == domain.type_index.end() ? -1 : it->second;
  };
  switch (object.kind) {
    case stap::ObjectKind::kBox: return find("box");
    case stap::ObjectKind::kHook: return find("tool");
    case stap::ObjectKind::kRack: return find("rack") >= 0 ? find("rack") : find("unmovable");
    case stap::ObjectKind::kTable: return find("unmovable");
  }
  return -1;
}

}  // namespace

SceneProblem scene_problem(const symbolic::Domain& domain, const stap::WorldSnapshot& scene, const std::string& goal,
                           const std::string& name) {
  for (const symbolic::Predicate& p : domain.predicates) {
    if (sim::find_predicate(p.name) == nullptr) {
      throw stap::InvalidArgumentError("domain '" + domain.name + "': predicate '" + p.name +
                                       "' has no geometric evaluator, so a scene cannot say whether it holds");
    }
  }
  // The objects: the domain's constants that name scene objects (the table), then the scene's own.
  std::vector<TypedObject> objects;
  for (const symbolic::Object& c : domain.constants) {
    if (scene.find_object(c.name) == nullptr) {
      throw stap::InvalidArgumentError("domain '" + domain.name + "' has the constant '" + c.name +
                                       "', which the scene lacks");
    }
    objects.push_back({c.name, c.type, true});
  }
  for (const stap::SceneObject& o : scene.objects) {
    if (domain.constant_index.count(o.name) > 0) continue;
    const int type = type_of(domain, o);
    if (type >= 0) objects.push_back({o.name, type, false});
  }

  sim::PredicateContext context;
  context.held_object = scene.held_object;
  context.grasp_transform = scene.grasp_transform;
  auto kind_of = [&](const std::string& object) -> std::optional<stap::ObjectKind> {
    const stap::SceneObject* o = scene.find_object(object);
    return o == nullptr ? std::nullopt : std::optional<stap::ObjectKind>(o->kind);
  };

  SceneProblem out;
  for (const symbolic::Predicate& p : domain.predicates) {
    std::vector<std::string> args(p.parameter_types.size());
    std::function<void(std::size_t)> tuples = [&](std::size_t i) {
      if (i == args.size()) {
        const sim::Predicate atom{p.name, args};
        if (!sim::validate_predicate(atom, kind_of).empty()) return;  // e.g. infront(box, box): false
        if (!sim::holds(atom, scene.objects, context)) return;
        std::string text = "(" + p.name;
        for (const std::string& a : args) text += " " + a;
        out.atoms.push_back(text + ")");
        return;
      }
      for (const TypedObject& o : objects) {
        if (!domain.is_subtype(o.type, p.parameter_types[i])) continue;
        bool repeated = false;
        for (std::size_t k = 0; k < i; ++k) repeated = repeated || args[k] == o.name;
        if (repeated) continue;
        args[i] = o.name;
        tuples(i + 1);
      }
    };
    tuples(0);
  }

  out.text = "; the scene's objects and the atoms the geometric evaluator finds true\n(define (problem " + name +
             ")\n  (:domain " + domain.name + ")\n  (:objects";
  for (const TypedObject& o : objects) {
    if (!o.constant) out.text += " " + o.name + " - " + domain.types[static_cast<std::size_t>(o.type)].name;
  }
  out.text += ")\n  (:init";
  for (const std::string& a : out.atoms) out.text += " " + a;
  out.text += ")\n  (:goal " + goal + "))\n";
  return out;
}

}  // namespace task_planner_server
