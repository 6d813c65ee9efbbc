// kerb.make(name) and kerb.VectorEnv: the envs of envs.h one at a time, and N of them stepped on
// Kerb's threads with the GIL released, auto-resetting as Gymnasium's vector envs do in
// AutoresetMode.SAME_STEP.
#include <chrono>
#include <memory>
#include <random>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "arrays.h"
#include "bindings.h"
#include "env/core/vector_env.h"
#include "envs.h"
#include "spaces.h"

namespace kerb::python {
namespace {

std::vector<py::ssize_t> obs_shape(const env::EnvSpec& s, py::ssize_t batch = 0) {
  std::vector<py::ssize_t> shape;
  if (batch > 0) shape.push_back(batch);
  for (int d : s.obs_shape) shape.push_back(d);
  return shape;
}

py::object obs_out(const env::EnvSpec& s, const std::uint8_t* data, py::ssize_t batch = 0) {
  if (s.obs_type == env::ObsType::kU8) return copy_out<std::uint8_t>(data, obs_shape(s, batch));
  return copy_out<float>(reinterpret_cast<const float*>(data), obs_shape(s, batch));
}

py::object observation_space(const env::EnvSpec& s) {
  return s.obs_type == env::ObsType::kU8 ? box(0, 255, obs_shape(s), "uint8") : box(-INFINITY, INFINITY, obs_shape(s), "float32");
}

py::object action_space(const env::EnvSpec& s) {
  if (s.discrete()) return discrete(s.num_actions);
  return box(std::vector<double>(s.action_low.begin(), s.action_low.end()),
             std::vector<double>(s.action_high.begin(), s.action_high.end()), {s.action_dim}, "float32");
}

py::dict episode_info(const env::EnvStep& r) {
  py::dict d;
  if (r.lap_finished) d["lap_finished"] = *r.lap_finished;
  if (r.episode_done) {
    py::dict ep;
    ep["r"] = r.episode_return;
    ep["l"] = r.episode_length;
    d["episode"] = ep;
  }
  return d;
}

// One env by name: Gymnasium's single-env API.
class Env {
 public:
  Env(const std::string& name, const py::kwargs& kw) : env_(make_env(name, kw)), obs_(env_->spec().obs_bytes()) {}
  py::tuple reset(const py::object& seed, const py::object& options) {
    if (!options.is_none()) throw py::value_error(env_->spec().name + " takes no reset options");
    env_->reset(seed_of(seed), obs_.data());
    return py::make_tuple(obs_out(env_->spec(), obs_.data()), py::dict());
  }
  py::tuple step(const py::object& action) {
    const auto& s = env_->spec();
    env::EnvStep r;
    if (s.discrete()) {
      const float a = static_cast<float>(discrete_action(action, s.num_actions));
      r = env_->step(&a, obs_.data());
    } else {
      const auto a = as_array<float>(action, {s.action_dim}, "action");
      r = env_->step(a.data(), obs_.data());
    }
    return py::make_tuple(obs_out(s, obs_.data()), r.reward, r.terminated, r.truncated, episode_info(r));
  }
  const env::EnvSpec& spec() const { return env_->spec(); }

 private:
  std::unique_ptr<env::Env> env_;
  std::vector<std::uint8_t> obs_;
};

class VectorEnv {
 public:
  VectorEnv(const std::string& name, int num_envs, int threads, std::uint64_t seed, const py::kwargs& kw) : seed_(seed) {
    if (num_envs < 1 || num_envs > 4096) throw py::value_error("num_envs must be in [1, 4096]");
    if (threads < 1 || threads > 256) throw py::value_error("threads must be in [1, 256]");
    // Made here, with the GIL (the keywords are Python objects); the vector env only moves them in.
    auto made = std::make_shared<std::vector<std::unique_ptr<env::Env>>>();
    for (int i = 0; i < num_envs; ++i) made->push_back(make_env(name, kw));
    envs_ = std::make_unique<env::VectorEnv>(num_envs, [made](int i) { return std::move((*made)[i]); }, threads);
    const auto& s = envs_->spec();
    width_ = s.discrete() ? 1 : s.action_dim;
    actions_.resize(static_cast<std::size_t>(num_envs) * width_);
  }

  py::tuple reset(const py::object& seed, const py::object& options) {
    if (!options.is_none()) throw py::value_error("VectorEnv.reset takes no options");
    if (const auto s = seed_of(seed)) seed_ = *s;
    {
      py::gil_scoped_release nogil;
      envs_->reset(seed_);
    }
    return py::make_tuple(obs_out(envs_->spec(), envs_->obs(), n()), py::dict());
  }

  py::tuple step(const py::object& actions) {
    const auto& s = envs_->spec();
    const float* a = nullptr;
    py::array_t<float, py::array::c_style | py::array::forcecast> held;
    if (s.discrete()) {
      const auto ints = as_array<long long>(actions, {n()}, "actions");
      for (py::ssize_t i = 0; i < n(); ++i) {
        const long long v = ints.data()[i];
        if (v < 0 || v >= s.num_actions)
          throw py::value_error("actions[" + std::to_string(i) + "] must be in [0, " + std::to_string(s.num_actions) + "), got " + std::to_string(v));
        actions_[static_cast<std::size_t>(i)] = static_cast<float>(v);
      }
      a = actions_.data();
    } else {
      held = as_array<float>(actions, {n(), s.action_dim}, "actions");
      a = held.data();  // read in place: the vector env copies each env's row
    }
    {
      py::gil_scoped_release nogil;
      envs_->step(a);
    }
    return results();
  }

  const env::EnvSpec& spec() const { return envs_->spec(); }
  py::ssize_t n() const { return envs_->size(); }

 private:
  py::tuple results() {
    const auto& s = envs_->spec();
    const auto& res = envs_->results();
    py::array_t<double> reward(n());
    py::array_t<bool> term(n()), trunc(n());
    py::array_t<double> ep_r(n());
    py::array_t<int> ep_l(n());
    py::array_t<bool> ep_mask(n()), final_mask(n());
    bool any_end = false;
    for (py::ssize_t i = 0; i < n(); ++i) {
      const env::EnvStep& r = res[static_cast<std::size_t>(i)];
      reward.mutable_data()[i] = r.reward;
      term.mutable_data()[i] = r.terminated;
      trunc.mutable_data()[i] = r.truncated;
      ep_mask.mutable_data()[i] = r.episode_done;
      ep_r.mutable_data()[i] = r.episode_done ? r.episode_return : 0.0;
      ep_l.mutable_data()[i] = r.episode_done ? r.episode_length : 0;
      final_mask.mutable_data()[i] = r.terminated || r.truncated;
      any_end |= r.terminated || r.truncated;
    }
    py::dict info;
    if (any_end) {
      py::dict ep;
      ep["r"] = ep_r;
      ep["l"] = ep_l;
      info["episode"] = ep;
      info["_episode"] = ep_mask;
      std::vector<std::uint8_t> finals(s.obs_bytes() * static_cast<std::size_t>(n()), 0);
      for (py::ssize_t i = 0; i < n(); ++i)
        if (final_mask.data()[i]) std::memcpy(finals.data() + s.obs_bytes() * i, envs_->final_obs(static_cast<int>(i)), s.obs_bytes());
      info["final_obs"] = obs_out(s, finals.data(), n());
      info["_final_obs"] = final_mask;
    }
    return py::make_tuple(obs_out(s, envs_->obs(), n()), reward, term, trunc, info);
  }

  std::unique_ptr<env::VectorEnv> envs_;
  std::uint64_t seed_;
  int width_ = 1;
  std::vector<float> actions_;
};

// The same loop as the Python benchmark, in C++: steps/s of `steps` steps with uniform random
// actions drawn before the clock starts.
double cpp_steps_per_s(const std::string& name, int num_envs, int threads, long steps, const py::kwargs& kw) {
  std::vector<std::unique_ptr<env::Env>> made;
  for (int i = 0; i < num_envs; ++i) made.push_back(make_env(name, kw));
  auto shared = std::make_shared<std::vector<std::unique_ptr<env::Env>>>(std::move(made));
  py::gil_scoped_release nogil;
  env::VectorEnv v(num_envs, [shared](int i) { return std::move((*shared)[i]); }, threads);
  const auto& s = v.spec();
  const int w = s.discrete() ? 1 : s.action_dim;
  const long calls = std::max(1L, steps / num_envs);
  std::vector<float> actions(static_cast<std::size_t>(calls) * num_envs * w);
  std::mt19937 rng(0);
  for (std::size_t k = 0; k < actions.size(); ++k) {
    const int j = static_cast<int>(k % w);
    if (s.discrete()) actions[k] = static_cast<float>(rng() % s.num_actions);
    else actions[k] = std::uniform_real_distribution<float>(s.action_low[j], s.action_high[j])(rng);
  }
  v.reset(0);
  const auto t0 = std::chrono::steady_clock::now();
  for (long c = 0; c < calls; ++c) v.step(actions.data() + static_cast<std::size_t>(c) * num_envs * w);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return static_cast<double>(calls * num_envs) / dt;
}

}  // namespace

void bind_env(py::module_& m) {
  py::class_<Env>(m, "Env", "One env by name (kerb.make): Gymnasium's reset/step API over Kerb's C++ env.")
      .def(py::init<const std::string&, const py::kwargs&>(), py::arg("name"))
      .def("reset", &Env::reset, py::arg("seed") = py::none(), py::arg("options") = py::none())
      .def("step", &Env::step, py::arg("action"))
      .def_property_readonly("observation_space", [](const Env& e) { return observation_space(e.spec()); })
      .def_property_readonly("action_space", [](const Env& e) { return action_space(e.spec()); })
      .def("close", [](Env&) {});
}

void bind_vector(py::module_& m) {
  py::class_<VectorEnv>(m, "VectorEnv", R"(num_envs copies of an env, stepped together on Kerb's threads with the GIL
released. Env i's k-th episode is seeded seed + i + k * num_envs. Auto-reset is Gymnasium's
AutoresetMode.SAME_STEP: the obs returned for an env that ended is the first of its next episode;
info["final_obs"][i] is its last (where info["_final_obs"][i]); info["episode"] = {"r", "l"}
(where info["_episode"][i]) are RecordEpisodeStatistics' return and length.)")
      .def(py::init<const std::string&, int, int, std::uint64_t, const py::kwargs&>(), py::arg("name"),
           py::arg("num_envs"), py::arg("threads") = 1, py::arg("seed") = 0)
      .def("reset", &VectorEnv::reset, py::arg("seed") = py::none(), py::arg("options") = py::none())
      .def("step", &VectorEnv::step, py::arg("actions"))
      .def_property_readonly("num_envs", &VectorEnv::n)
      .def_property_readonly("single_observation_space", [](const VectorEnv& e) { return observation_space(e.spec()); })
      .def_property_readonly("single_action_space", [](const VectorEnv& e) { return action_space(e.spec()); })
      .def("close", [](VectorEnv&) {});
  m.def("_cpp_steps_per_s", &cpp_steps_per_s, py::arg("name"), py::arg("num_envs"), py::arg("threads"), py::arg("steps"),
        "the benchmark's loop in C++: steps/s of random actions (drawn before the clock starts)");
}

}  // namespace kerb::python
