// kerb.CarRacing: Gymnasium's CarRacing-v3 API over env::CarRacing.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "arrays.h"
#include "bindings.h"
#include "env/carracing/car_racing.h"
#include "spaces.h"

namespace kerb::python {
namespace {

class CarRacing {
 public:
  CarRacing(bool continuous, bool domain_randomize, double lap_complete_percent, int max_episode_steps,
            bool fix_lap_completion)
      : env_(make_config(continuous, domain_randomize, lap_complete_percent, max_episode_steps, fix_lap_completion)) {}

  py::tuple reset(const py::object& seed, const py::object& options) {
    env::ResetOptions ro;
    if (!options.is_none()) {
      if (!py::isinstance<py::dict>(options)) throw py::type_error("options must be a dict or None");
      const py::dict d = options;
      for (const auto& kv : d) {
        const std::string key = py::str(kv.first);
        if (key != "randomize") throw py::value_error("unknown reset option '" + key + "'; CarRacing-v3 knows 'randomize'");
        ro.randomize = kv.second.cast<bool>();
      }
    }
    const cv::Mat& obs = env_.reset(seed_of(seed), ro);
    return py::make_tuple(frame(obs), py::dict());
  }

  py::tuple step(const py::object& action) {
    env::StepResult r;
    if (env_.config().continuous) {
      const auto a = as_array<float>(action, {3}, "action");
      const float* p = a.data();
      r = env_.step(env::Action{p[0], p[1], p[2]});
    } else {
      r = env_.step(discrete_action(action, env::kNumDiscreteActions));
    }
    py::dict info;
    if (r.info.lap_finished) info["lap_finished"] = *r.info.lap_finished;
    info["tiles_visited"] = r.info.tiles_visited;
    info["n_tiles"] = r.info.n_tiles;
    info["on_grass"] = r.info.on_grass;
    info["speed"] = r.info.speed;
    return py::make_tuple(frame(env_.observation()), r.reward, r.terminated, r.truncated, info);
  }

  py::array_t<std::uint8_t> render() {
    const cv::Mat f = env_.render_frame();
    return frame(f);
  }

  // The track as Gymnasium keeps it: (alpha, beta, x, y) per point.
  py::array_t<double> track() const {
    const auto& pts = env_.track().points;
    py::array_t<double> a({static_cast<py::ssize_t>(pts.size()), py::ssize_t(4)});
    auto m = a.mutable_unchecked<2>();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto n = static_cast<py::ssize_t>(i);
      m(n, 0) = pts[i].alpha, m(n, 1) = pts[i].beta, m(n, 2) = pts[i].x, m(n, 3) = pts[i].y;
    }
    return a;
  }

  py::dict hull() const {
    const b2Body* h = env_.car().hull();
    py::dict d;
    d["position"] = py::make_tuple(h->GetPosition().x, h->GetPosition().y);
    d["angle"] = h->GetAngle();
    d["linear_velocity"] = py::make_tuple(h->GetLinearVelocity().x, h->GetLinearVelocity().y);
    d["angular_velocity"] = h->GetAngularVelocity();
    return d;
  }

  py::object observation_space() const { return box(0, 255, {96, 96, 3}, "uint8"); }
  py::object action_space() const {
    if (!env_.config().continuous) return discrete(env::kNumDiscreteActions);
    return box({-1, 0, 0}, {1, 1, 1}, {3}, "float32");
  }
  int tile_visited_count() const { return env_.tile_visited_count(); }
  const env::CarRacingConfig& config() const { return env_.config(); }

 private:
  static env::CarRacingConfig make_config(bool continuous, bool domain_randomize, double lap_complete_percent,
                                          int max_episode_steps, bool fix_lap_completion) {
    env::CarRacingConfig c;
    c.continuous = continuous;
    c.domain_randomize = domain_randomize;
    c.lap_complete_percent = lap_complete_percent;
    c.max_episode_steps = max_episode_steps;
    c.fix_lap_completion = fix_lap_completion;
    if (!(lap_complete_percent > 0 && lap_complete_percent <= 1))
      throw py::value_error("lap_complete_percent must be in (0, 1], got " + std::to_string(lap_complete_percent));
    if (max_episode_steps < 0) throw py::value_error("max_episode_steps must be >= 0 (0: no limit)");
    return c;
  }
  static py::array_t<std::uint8_t> frame(const cv::Mat& m) {
    const cv::Mat c = m.isContinuous() ? m : m.clone();
    return copy_out<std::uint8_t>(c.data, {c.rows, c.cols, 3});
  }
  env::CarRacing env_;
};

}  // namespace

int discrete_action(const py::handle& action, int n) {
  py::object a = py::reinterpret_borrow<py::object>(action);
  if (py::isinstance<py::array>(a) && py::array(a).ndim() == 0) a = a.attr("item")();
  if (!py::isinstance<py::int_>(a) || py::isinstance<py::bool_>(a))
    throw py::type_error("a discrete action is an int in [0, " + std::to_string(n) + "), got " +
                         std::string(py::str(py::type::of(a).attr("__name__"))));
  const long v = a.cast<long>();
  if (v < 0 || v >= n) throw py::value_error("discrete action must be in [0, " + std::to_string(n) + "), got " + std::to_string(v));
  return static_cast<int>(v);
}

void bind_carracing(py::module_& m) {
  py::class_<CarRacing>(m, "CarRacing", R"(Gymnasium's CarRacing-v3 in C++ (Box2D physics, numpy's seed stream).

reset(seed=None, options=None) -> (obs, info); step(action) -> (obs, reward, terminated,
truncated, info). obs: (96, 96, 3) uint8 RGB. action: [steer, gas, brake] float32, or an int in
[0, 5) with continuous=False. info adds tiles_visited, n_tiles, on_grass and speed to Gymnasium's
lap_finished (on termination only).)")
      .def(py::init<bool, bool, double, int, bool>(), py::arg("continuous") = true, py::arg("domain_randomize") = false,
           py::arg("lap_complete_percent") = 0.95, py::arg("max_episode_steps") = 1000,
           py::arg("fix_lap_completion") = false)
      .def("reset", &CarRacing::reset, py::arg("seed") = py::none(), py::arg("options") = py::none())
      .def("step", &CarRacing::step, py::arg("action"))
      .def("render", &CarRacing::render, "the current state as a (400, 600, 3) RGB frame (Gymnasium's rgb_array)")
      .def("track", &CarRacing::track, "the track's points: an (N, 4) array of (alpha, beta, x, y)")
      .def("hull", &CarRacing::hull, "the car body's position, angle and velocities")
      .def_property_readonly("tile_visited_count", &CarRacing::tile_visited_count)
      .def_property_readonly("observation_space", &CarRacing::observation_space)
      .def_property_readonly("action_space", &CarRacing::action_space)
      .def_property_readonly("continuous", [](const CarRacing& e) { return e.config().continuous; })
      .def("close", [](CarRacing&) {});
}

}  // namespace kerb::python
