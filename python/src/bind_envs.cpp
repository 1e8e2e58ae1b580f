// metaacl._metaacl.ToyStudent and Box2dEnv: the toy environment as a student, and the Box2D
// worlds with gymnasium's reset/step conventions (metaacl.envs wraps them).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include "convert.hpp"
#include "metaacl/core/error.hpp"
#include "metaacl/core/rng.hpp"
#include "metaacl/envs/box2d/box2d_env.hpp"
#include "metaacl/envs/box2d/render.hpp"
#include "metaacl/envs/box2d/scene.hpp"
#include "metaacl/students/toy_student.hpp"

namespace metaacl::python {
namespace {

// A Box2D env with gymnasium's episode protocol: reset() gives the first observation; each
// reset without a seed draws the episode's terrain seed from a stream the last seed started.
class PyBox2dEnv {
 public:
  PyBox2dEnv(const std::string& world, const std::string& body, double leg_scale)
      : env_(box2d::parse_box2d_spec(world, body, leg_scale)), rng_(0) {
    const TaskSpace& space = env_.task_space();
    task_ = (space.lows() + space.highs()) / 2;  // until a task is given
  }

  py::tuple reset(std::optional<std::uint64_t> seed, std::optional<std::vector<double>> task) {
    if (seed) rng_ = Rng(*seed);
    if (task) {
      const Task t = Eigen::Map<const Eigen::VectorXd>(task->data(),
                                                       static_cast<Eigen::Index>(task->size()));
      env_.task_space().check_contains(t);
      task_ = t;
    }
    std::vector<float> observation;
    {
      py::gil_scoped_release release;
      observation = env_.reset(task_, rng_.next_u64());
    }
    started_ = true;
    py::dict info;
    info["task"] = to_numpy(task_);
    return py::make_tuple(to_numpy(observation), info);
  }

  py::tuple step(const std::vector<float>& action) {
    if (!started_) throw InvalidArgument("step() before reset()");
    if (static_cast<int>(action.size()) != env_.action_size()) {
      throw InvalidArgument(fmt::format("action of size {}: {} takes {}", action.size(),
                                        env_.name(), env_.action_size()));
    }
    StepResult result;
    {
      py::gil_scoped_release release;
      result = env_.step(action);
    }
    const bool terminated = result.done && !result.truncated;
    if (result.done) started_ = false;
    py::dict info;
    return py::make_tuple(to_numpy(result.observation), result.reward, terminated,
                          result.truncated, info);
  }

  py::array_t<std::uint8_t> render() const {
    const box2d::RgbImage image = box2d::render_scene_rgb(env_.scene(false));
    py::array_t<std::uint8_t> out({image.height, image.width, 3});
    std::copy(image.pixels.begin(), image.pixels.end(), out.mutable_data());
    return out;
  }

  const box2d::Box2dEnv& env() const { return env_; }

 private:
  box2d::Box2dEnv env_;
  Rng rng_;
  Task task_;
  bool started_ = false;
};

py::dict observation_bounds(const Environment& env) {
  std::vector<double> low, high;
  std::vector<std::string> names;
  for (const auto& entry : env.observation_layout()) {
    low.push_back(entry.low);
    high.push_back(entry.high);
    names.push_back(entry.name);
  }
  py::dict out;
  out["low"] = low;
  out["high"] = high;
  out["names"] = names;
  return out;
}

}  // namespace

void bind_envs(py::module_& m) {
  py::class_<ToyStudent>(m, "ToyStudent", "The toy environment as a student (paper §4.1).")
      .def(py::init([](const std::string& variant, int student_type) {
             return ToyStudent(parse_toy_variant(variant), student_type);
           }),
           py::arg("variant") = "v1", py::arg("student_type") = 0)
      .def("train_episode", &ToyStudent::train_episode, py::arg("task"),
           "One training episode; returns its reward in [0, 1].")
      .def("test_episode", &ToyStudent::test_episode, py::arg("task"))
      .def("score", &ToyStudent::score, "% of the 400 cells mastered (count > 75).")
      .def("kc", [](ToyStudent& s) { return to_numpy(s.kc()); },
           "The KC vector: the 400 cell counts.")
      .def_property_readonly("episodes", &ToyStudent::steps)
      .def_property_readonly("task_space",
                             [](const ToyStudent& s) { return describe_task_space(s.task_space()); });
  py::class_<PyBox2dEnv>(m, "Box2dEnv", "A Box2D world of the paper (use metaacl.envs).")
      .def(py::init<const std::string&, const std::string&, double>(), py::arg("world"),
           py::arg("body"), py::arg("leg_scale") = 1.0)
      .def("reset", &PyBox2dEnv::reset, py::arg("seed") = py::none(), py::arg("task") = py::none())
      .def("step", &PyBox2dEnv::step, py::arg("action"))
      .def("render", &PyBox2dEnv::render, "The current view as an RGB uint8 array (H, W, 3).")
      .def_property_readonly("action_size", [](const PyBox2dEnv& e) { return e.env().action_size(); })
      .def_property_readonly("observation_bounds",
                             [](const PyBox2dEnv& e) { return observation_bounds(e.env()); })
      .def_property_readonly("task_space",
                             [](const PyBox2dEnv& e) { return describe_task_space(e.env().task_space()); })
      .def_property_readonly("max_episode_steps",
                             [](const PyBox2dEnv& e) { return e.env().max_episode_steps(); })
      .def_property_readonly("reward_range", [](const PyBox2dEnv& e) {
        return std::make_pair(e.env().reward_range().low, e.env().reward_range().high);
      });
}

}  // namespace metaacl::python
