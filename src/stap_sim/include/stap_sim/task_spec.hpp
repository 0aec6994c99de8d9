#pragma once

/// @file
/// Task specifications: the evaluation tasks of reference §4 and the per-skill training distributions of
/// §5.1, read from YAML files (format: config/tasks/README.md).
///
/// A task names its objects (slots), a plan skeleton and the initial-state predicates a scene must satisfy.
/// A training distribution has several weighted variants (sub-tasks) and slots whose object is drawn per
/// scene: from a list of variants that may include Null (absent), or from a group of objects shared by
/// several slots. An evaluation task is the special case of one variant and fixed slots.
///
/// Finding task files (load_task, list_tasks, resolve_tasks_dir), first match wins:
///   1. an explicit directory passed by the caller (e.g. `stap_sim sample --tasks-dir DIR`);
///   2. the environment variable STAP_TASKS_DIR;
///   3. the installed share/stap_sim/tasks/ next to the lib/ directory holding libstap_sim.so;
///   4. the `fallback` parameter, which defaults to the source tree's config/tasks/ (compiled in from this
///      file's location, so tests and uninstalled builds find the tasks).
/// A directory named in 1 or 2 must exist (a typo is an error, never a silent fall-through).

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "stap_core/errors.hpp"
#include "stap_core/object_state.hpp"
#include "stap_sim/predicates.hpp"
#include "stap_sim/primitive.hpp"

namespace stap::sim {

/// A task file that cannot be used. The message starts with "<file>:<line>:" and names the entry and what
/// is wrong (unknown predicate, wrong arity, unknown object, skill arity, missing placement, ...).
class TaskSpecError : public InvalidArgumentError {
 public:
  using InvalidArgumentError::InvalidArgumentError;
};

// ---- object catalogue -------------------------------------------------------------------------------------

/// The objects a task may use: "table", "rack", "hook", "blue_box", "red_box", "yellow_box", "cyan_box"
/// (reference §1.3; boxes with the HEAD sizes unless the scene builder is told otherwise).
const std::vector<std::string>& catalogue_names();

/// Kind of a catalogue object, std::nullopt for another name.
std::optional<ObjectKind> catalogue_kind(std::string_view name);

/// The catalogue object `catalogue_name` as a scene object called `name`, resting on the table at the
/// origin with yaw 0 (a pose to be replaced). `box_sizes` is "head" or "paper" (scene.hpp).
/// @throws stap::NotFoundError for a name outside the catalogue.
SceneObject make_catalogue_object(const std::string& catalogue_name, const std::string& name,
                                  const std::string& box_sizes = "head");

// ---- the specification ------------------------------------------------------------------------------------

/// One step of a plan skeleton, e.g. pull(blue_box, hook).
struct SkeletonAction {
  Skill skill = Skill::kPick;
  std::vector<std::string> args;

  /// "pull(blue_box, hook)".
  std::string to_string() const;
  /// The primitive call with `action` (normalised).
  PrimitiveCall call(const Action& action = {}) const;
  bool operator==(const SkeletonAction& o) const { return skill == o.skill && args == o.args; }
};

/// An object slot of the scene.
struct ObjectSlot {
  /// Scene object name (unique): what skeletons and predicates refer to.
  std::string name;
  /// Candidate catalogue objects; std::nullopt is a Null (absent) entry. One entry for a fixed slot.
  /// Empty for a group slot.
  std::vector<std::optional<std::string>> variants;
  /// Non-empty: the object is drawn from this group.
  std::string group;
  /// Kind of the object in this slot (every real candidate has it).
  ObjectKind kind = ObjectKind::kBox;
  /// Line in the source file (1-based; 0 when unknown).
  int line = 0;

  /// A slot that always holds the same catalogue object.
  bool fixed() const { return group.empty() && variants.size() == 1 && variants[0].has_value(); }
};

/// Objects shared by several slots: each scene assigns distinct members (or Null) to the group's slots.
struct ObjectGroup {
  std::string name;
  std::vector<std::string> members;
  /// Number of Null entries of the group.
  int nulls = 0;
  int line = 0;
};

/// One sub-task: what to do and what must hold initially.
struct TaskVariant {
  /// Normalised probability of drawing this variant (all variants of a file sum to 1).
  double probability = 1.0;
  std::vector<SkeletonAction> skeleton;
  std::vector<Predicate> initial_state;
  /// Optional free text.
  std::string description;
  int line = 0;
};

struct TaskSpec {
  std::string name;
  std::string description;
  /// Where it came from (file path, or the name given to parse_task_spec).
  std::string source;
  /// Slots in scene order (the table included); the order fixes the observation rows.
  std::vector<ObjectSlot> objects;
  std::vector<ObjectGroup> groups;
  std::vector<TaskVariant> variants;

  /// True for a training distribution: several variants or a slot that is not fixed.
  bool is_distribution() const;
  const ObjectSlot* find_slot(std::string_view name) const;
  const ObjectGroup* find_group(std::string_view name) const;
};

/// Parses and validates a task from YAML text. `source` names it in error messages.
/// @throws TaskSpecError (see the class).
TaskSpec parse_task_spec(const std::string& yaml_text, const std::string& source = "<string>");

/// Reads and parses a task file.
/// @throws stap::NotFoundError if the file cannot be read; TaskSpecError if it is not a valid task.
TaskSpec load_task_spec(const std::filesystem::path& file);

// ---- finding task files -------------------------------------------------------------------------------------

/// The source tree's config/tasks/ (compiled in: the macro STAP_SIM_SOURCE_TASKS_DIR if the build defines
/// it, otherwise derived from this library's source path; it may not exist on an installed system).
std::filesystem::path source_tasks_dir();

/// share/stap_sim/tasks/ beside the lib/ directory holding this library (it may not exist).
std::filesystem::path installed_tasks_dir();

/// The tasks directory by the rule of the file comment.
/// @throws stap::NotFoundError if an explicit or STAP_TASKS_DIR directory does not exist, or if none is found.
std::filesystem::path resolve_tasks_dir(const std::filesystem::path& explicit_dir = {},
                                        const std::filesystem::path& fallback = source_tasks_dir());

/// Names (file stems of *.yaml) of the tasks in `dir` (resolved as above when empty), sorted.
std::vector<std::string> list_tasks(const std::filesystem::path& dir = {});

/// Loads the task `name` from `dir` (resolved as above when empty): the file <dir>/<name>.yaml, whose `name`
/// must be `name`. A `name` that is a path to an existing .yaml file is loaded directly.
/// @throws stap::NotFoundError naming the directory and the available tasks; TaskSpecError for a bad file.
TaskSpec load_task(const std::string& name, const std::filesystem::path& dir = {});

}  // namespace stap::sim
