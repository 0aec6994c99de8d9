#include "skill_server/conversions.hpp"

#include <cmath>
#include <set>

#include "stap_core/errors.hpp"

namespace skill_server {

namespace msg = stap::msg;
using stap::InvalidArgumentError;

namespace {

void put(const msg::Vector3& v, double* out, const std::string& field) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(out[i])) throw InvalidArgumentError(field + " is not finite");
  }
}

// Row features in the reference order: position, axis-angle, box size, head length, handle length, handle y.
void put_row(const msg::ObjectState& o, double* row, const std::string& field, bool shape) {
  put(o.position(), row, field + ".position");
  put(o.axis_angle(), row + 3, field + ".axis_angle");
  if (!shape) return;
  put(o.box_size(), row + 6, field + ".box_size");
  if (row[6] < 0 || row[7] < 0 || row[8] < 0) throw InvalidArgumentError(field + ".box_size is negative");
  const double rest[3] = {o.head_length(), o.handle_length(), o.handle_y()};
  const char* names[3] = {"head_length", "handle_length", "handle_y"};
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(rest[i])) throw InvalidArgumentError(field + "." + names[i] + " is not finite");
    row[9 + i] = rest[i];
  }
}

msg::Vector3 vector3(const double* v) {
  msg::Vector3 out;
  out.x(v[0]);
  out.y(v[1]);
  out.z(v[2]);
  return out;
}

void get_row(const double* row, msg::ObjectState& o) {
  o.position(vector3(row));
  o.axis_angle(vector3(row + 3));
  o.box_size(vector3(row + 6));
  o.head_length(row[9]);
  o.handle_length(row[10]);
  o.handle_y(row[11]);
}

}  // namespace

Scene scene_from_message(const msg::WorldState& state, const std::string& field) {
  Scene scene;
  scene.message = state;
  const auto& objects = state.objects();
  if (objects.size() >= static_cast<std::size_t>(stap::kMaxObjects)) {
    throw InvalidArgumentError(field + ".objects has " + std::to_string(objects.size()) + " entries; at most " +
                               std::to_string(stap::kMaxObjects - 1) + " fit the state");
  }
  put_row(state.end_effector(), scene.observation.row(0).data(), field + ".end_effector", false);
  std::set<std::string> names;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string f = field + ".objects[" + std::to_string(i) + "]";
    const msg::ObjectState& o = objects[i];
    if (o.name().empty()) throw InvalidArgumentError(f + ".name is empty");
    if (!names.insert(o.name()).second) throw InvalidArgumentError(f + ".name '" + o.name() + "' is repeated");
    if (!stap::parse_object_kind(o.kind())) {
      throw InvalidArgumentError(f + ".kind '" + o.kind() + "' is not one of table, box, hook, rack");
    }
    put_row(o, scene.observation.row(static_cast<Eigen::Index>(i) + 1).data(), f, true);
  }
  scene.num_object_rows = static_cast<int>(objects.size());
  return scene;
}

std::vector<int> argument_rows(const Scene& scene, const msg::SkillCall& call,
                               const stap::nn::SkillSignature& signature, const std::string& field) {
  const auto& args = call.arguments();
  const std::size_t max = signature.argument_types.size();
  if (args.size() < static_cast<std::size_t>(signature.min_arguments) || args.size() > max) {
    throw InvalidArgumentError(field + ": " + signature.name + " takes " + std::to_string(signature.min_arguments) +
                               (max > static_cast<std::size_t>(signature.min_arguments) ? "–" + std::to_string(max) : "") +
                               " arguments, got " + std::to_string(args.size()));
  }
  std::vector<int> rows;
  for (std::size_t a = 0; a < args.size(); ++a) {
    int row = -1;
    for (std::size_t i = 0; i < scene.message.objects().size(); ++i) {
      if (scene.message.objects()[i].name() == args[a]) row = static_cast<int>(i) + 1;
    }
    if (row < 0) {
      throw InvalidArgumentError(field + ".arguments[" + std::to_string(a) + "]: no object '" + args[a] +
                                 "' in the state");
    }
    for (int r : rows) {
      if (r == row) throw InvalidArgumentError(field + ".arguments: '" + args[a] + "' is repeated");
    }
    rows.push_back(row);
  }
  return rows;
}

msg::WorldState to_world_state(const Scene& scene, const stap::Observation& observation) {
  msg::WorldState out = scene.message;
  get_row(observation.row(0).data(), out.end_effector());
  for (std::size_t i = 0; i < out.objects().size(); ++i) {
    get_row(observation.row(static_cast<Eigen::Index>(i) + 1).data(), out.objects()[i]);
  }
  return out;
}

}  // namespace skill_server
