// kerb.Hopper, Walker2d, HalfCheetah, Ant: Gymnasium's v4 MuJoCo tasks over env::Locomotion, with
// Gymnasium's keyword arguments and float64 observations.
#include <cmath>
#include <memory>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "arrays.h"
#include "bindings.h"
#include "env/mujoco/locomotion.h"
#include "env/mujoco/offscreen.h"
#include "spaces.h"

namespace kerb::python {
namespace {

env::Interval range_of(const py::handle& v, const std::string& key) {
  const auto t = v.cast<std::vector<double>>();
  if (t.size() != 2) throw py::value_error(key + " is a (low, high) pair");
  return {t[0], t[1]};
}

env::LocomotionConfig config_of(const std::string& task, const py::kwargs& kw) {
  env::LocomotionConfig c = env::LocomotionConfig::defaults(env::parse_locomotion_task(task));
  for (const auto& item : kw) {
    const std::string k = py::str(item.first);
    const py::handle v = item.second;
    if (k == "forward_reward_weight") c.forward_reward_weight = v.cast<double>();
    else if (k == "ctrl_cost_weight") c.ctrl_cost_weight = v.cast<double>();
    else if (k == "healthy_reward") c.healthy_reward = v.cast<double>();
    else if (k == "terminate_when_unhealthy") c.terminate_when_unhealthy = v.cast<bool>();
    else if (k == "healthy_state_range") c.healthy_state = range_of(v, k);
    else if (k == "healthy_z_range") c.healthy_z = range_of(v, k);
    else if (k == "healthy_angle_range") c.healthy_angle = range_of(v, k);
    else if (k == "reset_noise_scale") c.reset_noise_scale = v.cast<double>();
    else if (k == "exclude_current_positions_from_observation") c.exclude_current_positions_from_observation = v.cast<bool>();
    else if (k == "use_contact_forces") c.use_contact_forces = v.cast<bool>();
    else if (k == "contact_cost_weight") c.contact_cost_weight = v.cast<double>();
    else if (k == "contact_force_range") c.contact_force = range_of(v, k);
    else if (k == "floor_friction_scale") c.floor_friction_scale = v.cast<double>();
    else if (k == "max_episode_steps") c.max_episode_steps = v.cast<int>();
    else if (k == "xml_file") c.model_path = v.cast<std::string>();
    else
      throw py::type_error("unexpected keyword argument '" + k + "' for " + task +
                           "; known: forward_reward_weight, ctrl_cost_weight, healthy_reward, terminate_when_unhealthy, "
                           "healthy_state_range, healthy_z_range, healthy_angle_range, reset_noise_scale, "
                           "exclude_current_positions_from_observation, use_contact_forces, contact_cost_weight, "
                           "contact_force_range, floor_friction_scale, max_episode_steps, xml_file");
  }
  c.validate();
  return c;
}

class Locomotion {
 public:
  Locomotion(const std::string& task, const py::kwargs& kw) : task_(task), env_(config_of(task, kw)) {}

  py::tuple reset(const py::object& seed, const py::object& options) {
    if (!options.is_none() && !(py::isinstance<py::dict>(options) && py::len(options) == 0))
      throw py::value_error(task_ + " takes no reset options");
    const auto& obs = env_.reset(seed_of(seed));
    return py::make_tuple(copy_out<double>(obs.data(), {static_cast<py::ssize_t>(obs.size())}), py::dict());
  }

  py::tuple step(const py::object& action) {
    const auto a = as_array<double>(action, {env_.action_size()}, "action");
    const env::LocomotionStep r = env_.step(a.data());
    const auto& obs = env_.observation();
    return py::make_tuple(copy_out<double>(obs.data(), {static_cast<py::ssize_t>(obs.size())}), r.reward, r.terminated,
                          r.truncated, info(r.info));
  }

  py::array_t<std::uint8_t> render() {
    if (!renderer_)
      renderer_ = std::make_unique<env::OffscreenRenderer>(env_.mutable_model(), env::kRobotVideoSize, env::kRobotVideoSize);
    const cv::Mat& f = renderer_->render(env_.mutable_data(), env::chase_camera(env_.config().task));
    return copy_out<std::uint8_t>(f.data, {f.rows, f.cols, 3});
  }

  py::object observation_space() const {
    return box(-INFINITY, INFINITY, {env_.obs_size()}, "float64");
  }
  py::object action_space() const {
    std::vector<double> lo, hi;
    for (int i = 0; i < env_.action_size(); ++i) lo.push_back(env_.action_low(i)), hi.push_back(env_.action_high(i));
    return box(lo, hi, {env_.action_size()}, "float32");
  }
  double dt() const { return env_.dt(); }
  py::array_t<double> qpos() const { return copy_out<double>(env_.data()->qpos, {env_.model()->nq}); }
  py::array_t<double> qvel() const { return copy_out<double>(env_.data()->qvel, {env_.model()->nv}); }

 private:
  py::dict info(const env::LocomotionInfo& i) const {
    py::dict d;
    d["x_position"] = i.x_position;
    d["x_velocity"] = i.x_velocity;
    const auto t = env_.config().task;
    if (t == env::LocomotionTask::kAnt) {
      d["y_position"] = i.y_position;
      d["y_velocity"] = i.y_velocity;
      d["reward_forward"] = i.reward_forward;
      d["reward_survive"] = i.reward_survive;
      d["distance_from_origin"] = std::hypot(i.x_position, i.y_position);
      if (env_.config().use_contact_forces) d["reward_contact"] = -i.contact_cost;
    }
    if (t == env::LocomotionTask::kHalfCheetah) d["reward_run"] = i.reward_forward;
    if (t == env::LocomotionTask::kAnt || t == env::LocomotionTask::kHalfCheetah) d["reward_ctrl"] = i.reward_ctrl;
    return d;
  }
  std::string task_;
  env::Locomotion env_;
  std::unique_ptr<env::OffscreenRenderer> renderer_;
};

}  // namespace

void bind_locomotion(py::module_& m) {
  py::class_<Locomotion>(m, "Locomotion", R"(One of Gymnasium's v4 MuJoCo tasks on MuJoCo 2.2.2: "hopper",
"walker2d", "halfcheetah" or "ant", with Gymnasium's keyword arguments. Observations are float64
as Gymnasium's; actions are passed on unclipped, as Gymnasium's are. Use kerb.Hopper() etc.)")
      .def(py::init<const std::string&, const py::kwargs&>(), py::arg("task"))
      .def("reset", &Locomotion::reset, py::arg("seed") = py::none(), py::arg("options") = py::none())
      .def("step", &Locomotion::step, py::arg("action"))
      .def("render", &Locomotion::render, "a (480, 480, 3) RGB frame from a camera following the robot")
      .def_property_readonly("observation_space", &Locomotion::observation_space)
      .def_property_readonly("action_space", &Locomotion::action_space)
      .def_property_readonly("dt", &Locomotion::dt)
      .def("qpos", &Locomotion::qpos)
      .def("qvel", &Locomotion::qvel)
      .def("close", [](Locomotion&) {});
}

}  // namespace kerb::python
