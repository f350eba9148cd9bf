// Python bindings of uvtrack (pybind11): load a scenario, read and change its numeric fields by
// their VectorArchive names, run a controller with a seed, and get the log as numpy arrays (views
// of the run's own columns, no copy) and the metrics as a dict. docs/python.md.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uvtrack/campaign/campaign.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/control/controller.hpp"
#include "uvtrack/scenario/runner.hpp"
#include "uvtrack/scenario/scenario.hpp"
#include "uvtrack/scenario/vector_archive.hpp"
#include "uvtrack/sim/simulator.hpp"

namespace py = pybind11;

namespace uvtrack::python {
namespace {

/// A finished run: the simulator's result and its summary (metrics with the scenario's window).
/// The log's columns stay owned here; `column()` hands out read-only numpy views of them that keep
/// this object alive.
struct Run {
  sim::RunResult result;
  scenario::RunSummary summary;
};

std::size_t ControllerIndex(const scenario::Scenario& s, const py::object& controller) {
  if (controller.is_none()) return 0;
  if (py::isinstance<py::str>(controller)) {
    const std::string name = controller.cast<std::string>();
    std::string known;
    for (std::size_t i = 0; i < s.num_controllers(); ++i) {
      if (s.controller_name(i) == name) return i;
      known += (known.empty() ? "" : ", ") + s.controller_name(i);
    }
    throw py::key_error("no controller '" + name + "' in scenario " + s.name() + "; controllers: " + known);
  }
  const auto i = controller.cast<long long>();
  if (i < 0 || static_cast<std::size_t>(i) >= s.num_controllers()) {
    throw py::index_error("controller index " + std::to_string(i) + " outside 0.." +
                          std::to_string(s.num_controllers() - 1));
  }
  return static_cast<std::size_t>(i);
}

std::vector<scenario::VectorArchive::Field> Selection(const std::vector<std::string>& names) {
  std::vector<scenario::VectorArchive::Field> f;
  for (const auto& n : names) {
    scenario::VectorArchive::Field field;
    field.name = n;
    f.push_back(field);
  }
  return f;
}

/// A controller written in Python: f(t, eta, nu, eta_d, nu_d) -> tau (six numbers), called at
/// every control sample with numpy arrays (eta = x, y, z, phi, theta, psi in NED; nu = u, v, w, p,
/// q, r; eta_d, nu_d the reference's pose and body velocity). The callable keeps its own state, if
/// any. Compute takes the GIL for the call (the run releases it); a Python exception, or a result
/// that is not six finite numbers, ends the run and is raised by Scenario.run.
class PythonController final : public control::Controller {
 public:
  /// `telemetry`: names of the signals the callable returns with tau, logged as tel.<name>.
  PythonController(py::function f, std::vector<std::string> telemetry)
      : f_(std::move(f)), names_(std::move(telemetry)) {}
  ~PythonController() override {
    py::gil_scoped_acquire gil;
    f_ = py::function();
  }
  std::string_view type() const override { return "python"; }
  const std::vector<std::string>& telemetry_names() const override { return names_; }
  std::unique_ptr<control::ControllerState> CreateState() const override {
    return std::make_unique<control::ControllerState>();
  }
  void Compute(const control::ControlInput& in, control::ControllerState*, control::ControlOutput* out) const override {
    py::gil_scoped_acquire gil;
    auto vec = [](const Vector6& v) {
      py::array_t<double> a(6);
      for (int k = 0; k < 6; ++k) a.mutable_at(k) = v[k];
      return a;
    };
    const py::object result = f_(in.t, vec(in.x->eta()), vec(in.x->nu), vec(in.ref->eta), vec(in.ref->nu));
    py::object r = result;
    if (!names_.empty()) {
      // (tau, values): the telemetry in the order of the names given to run().
      if (!py::isinstance<py::tuple>(result) || py::len(result) != 2) {
        throw py::value_error("a Python controller run with telemetry must return a pair (tau, values), got " +
                              std::string(py::str(py::type::of(result))) + " at t = " + std::to_string(in.t) + " s");
      }
      const py::tuple pair = result.cast<py::tuple>();
      r = pair[0];
      const py::array_t<double, py::array::c_style | py::array::forcecast> v(pair[1]);
      if (v.ndim() != 1 || static_cast<std::size_t>(v.size()) != names_.size()) {
        throw py::value_error("a Python controller returned " + std::to_string(v.size()) + " telemetry values for " +
                              std::to_string(names_.size()) + " names at t = " + std::to_string(in.t) + " s");
      }
      for (std::size_t k = 0; k < names_.size(); ++k) out->telemetry[k] = v.at(static_cast<py::ssize_t>(k));
    }
    const py::array_t<double, py::array::c_style | py::array::forcecast> tau(r);
    if (tau.ndim() != 1 || tau.size() != 6) {
      throw py::value_error("a Python controller must return six numbers (tau: X, Y, Z, K, M, N), got an array of " +
                            std::to_string(tau.size()) + " at t = " + std::to_string(in.t) + " s");
    }
    for (int k = 0; k < 6; ++k) {
      const double v = tau.at(k);
      if (!std::isfinite(v)) {
        throw py::value_error("a Python controller returned a non-finite tau[" + std::to_string(k) + "] at t = " +
                              std::to_string(in.t) + " s");
      }
      out->tau[k] = v;
    }
  }

 private:
  py::function f_;
  std::vector<std::string> names_;
};

/// The telemetry names of a Python controller: each a non-empty [A-Za-z0-9_.] name, no repeats.
std::vector<std::string> TelemetryNames(const py::object& telemetry) {
  std::vector<std::string> names;
  if (telemetry.is_none()) return names;
  if (py::isinstance<py::str>(telemetry)) throw py::type_error("telemetry must be a list of names, not one string");
  for (const py::handle h : telemetry) {
    if (!py::isinstance<py::str>(h)) throw py::type_error("telemetry names must be strings");
    const std::string n = h.cast<std::string>();
    const bool ok = !n.empty() && std::all_of(n.begin(), n.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
    });
    if (!ok) throw py::value_error("telemetry name '" + n + "': use letters, digits, '_' and '.' only");
    if (std::find(names.begin(), names.end(), n) != names.end()) {
      throw py::value_error("telemetry name '" + n + "' is given twice");
    }
    names.push_back(n);
  }
  return names;
}

std::shared_ptr<Run> RunScenario(const scenario::Scenario& s, const py::object& controller,
                                 std::optional<std::uint64_t> seed, const py::object& telemetry) {
  const bool python = !controller.is_none() && !py::isinstance<py::str>(controller) && !py::isinstance<py::int_>(controller);
  if (python && !PyCallable_Check(controller.ptr())) {
    throw py::type_error("controller must be an index, a name of the scenario's controllers, or a callable");
  }
  if (!python && !telemetry.is_none()) {
    throw py::value_error("telemetry names are for a Python controller; a scenario controller logs its own");
  }
  const std::size_t i = python ? 0 : ControllerIndex(s, controller);
  std::shared_ptr<const control::Controller> py_controller;
  if (python) py_controller = std::make_shared<PythonController>(controller.cast<py::function>(), TelemetryNames(telemetry));
  auto run = std::make_shared<Run>();
  {
    py::gil_scoped_release release;  // the simulation takes the GIL only to call a Python controller
    scenario::RunSetup setup = seed ? s.Realize(i, *seed) : s.Build(i);
    if (python) {
      // The same plant, reference and loop as the scenario's first controller, driven by the callable.
      const sim::Simulator& base = *setup.simulator;
      setup.simulator = std::make_shared<const sim::Simulator>(base.shared_plant(), base.shared_reference(), py_controller,
                                                               base.config());
      setup.controller_name = "python";
      setup.controller_type = "python";
    }
    const auto t0 = std::chrono::steady_clock::now();
    run->result = setup.simulator->Run(setup.initial_state, setup.seed);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    run->summary = scenario::Summarize(s, setup, run->result, wall);
    setup.simulator.reset();  // drop the Python controller while the GIL is released ...
  }
  py_controller.reset();      // ... and here, holding it
  return run;
}

py::array_t<double> ColumnView(const std::shared_ptr<Run>& run, const std::string& name) {
  const int c = run->result.log.index(name);
  if (c < 0) throw py::key_error("the log has no column '" + name + "' (Run.columns lists them)");
  const std::vector<double>& v = run->result.log.column(c);
  // A view of the column, owned by `run` (the capsule keeps it alive), read-only.
  py::array_t<double> a({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(double))}, v.data(),
                        py::cast(run));
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

}  // namespace
}  // namespace uvtrack::python

PYBIND11_MODULE(_uvtrack, m) {
  using namespace uvtrack;
  using uvtrack::python::Run;
  m.doc() = "uvtrack's compiled part; import it as `uvtrack` (python/uvtrack/__init__.py, docs/python.md)";
  m.attr("__version__") = UVTRACK_VERSION;

  // Bad input (a scenario error with its file, line and key) is a ValueError with that message.
  static py::exception<Error> error(m, "Error", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });

  py::class_<scenario::Scenario>(m, "Scenario",
                                 "A validated scenario (immutable; with_values returns an edited copy).")
      .def_static(
          "load",
          [](const std::string& path, const std::vector<std::string>& sets) {
            return scenario::Scenario::Load(path, sets);
          },
          py::arg("path"), py::arg("sets") = std::vector<std::string>{},
          "Loads a scenario file; `sets` are --set style overrides ('simulation.duration=20').")
      .def_static(
          "from_text",
          [](const std::string& text, const std::string& label, const std::string& base_dir,
             const std::vector<std::string>& sets) { return scenario::Scenario::FromText(text, label, base_dir, sets); },
          py::arg("text"), py::arg("label") = "python.yaml", py::arg("base_dir") = ".",
          py::arg("sets") = std::vector<std::string>{},
          "Parses a scenario from YAML text (`label` names it in error messages).")
      .def_property_readonly("name", &scenario::Scenario::name)
      .def_property_readonly("description", &scenario::Scenario::description)
      .def_property_readonly("controllers",
                             [](const scenario::Scenario& s) {
                               std::vector<std::string> n;
                               for (std::size_t i = 0; i < s.num_controllers(); ++i) n.push_back(s.controller_name(i));
                               return n;
                             })
      .def_property_readonly("warnings", &scenario::Scenario::warnings)
      .def("resolved_yaml", &scenario::Scenario::ResolvedYaml, "The scenario with every default written out.")
      .def(
          "fields", [](const scenario::Scenario& s) { return scenario::VectorArchive::Names(s.spec()); },
          "Names of every numeric field (VectorArchive names: 'controllers[0].kp[2]', 'simulation.dt', ...).")
      .def(
          "values",
          [](const scenario::Scenario& s, const std::vector<std::string>& names) {
            const scenario::VectorArchive va(s.spec(), uvtrack::python::Selection(names));
            const Eigen::VectorXd x = va.Get(s.spec());
            py::dict d;
            for (int i = 0; i < va.size(); ++i) d[py::str(va.names()[static_cast<std::size_t>(i)])] = x[i];
            return d;
          },
          py::arg("names"),
          "Values of the named fields as a dict; a vector name ('controllers[0].kp') expands to its elements.")
      .def(
          "with_values",
          [](const scenario::Scenario& s, const std::map<std::string, double>& values) {
            std::vector<std::string> names;
            Eigen::VectorXd x(static_cast<Eigen::Index>(values.size()));
            for (const auto& [k, v] : values) {
              x[static_cast<Eigen::Index>(names.size())] = v;
              names.push_back(k);
            }
            const scenario::VectorArchive va(s.spec(), uvtrack::python::Selection(names));
            if (va.size() != x.size()) {
              throw Error("with_values: every name must select one number (an element such as 'controllers[0].kp[0]', "
                          "not a whole vector)");
            }
            scenario::ScenarioSpec spec = s.spec();
            va.Set(x, &spec);
            return scenario::Scenario::FromSpec(std::move(spec));  // validated again
          },
          py::arg("values"), "A copy with the named numeric fields set (validated like a scenario file).")
      .def("run", &uvtrack::python::RunScenario, py::arg("controller") = py::none(), py::arg("seed") = py::none(),
           py::arg("telemetry") = py::none(),
           "Simulates one controller: an index or a name of the scenario's controllers (default the first), or a "
           "Python callable f(t, eta, nu, eta_d, nu_d) -> tau driving the scenario's plant and reference in the "
           "loop of its first controller. With `seed`, the run is realized with that seed (plant perturbation, "
           "current, sensor noise); without, the scenario's own seed. With `telemetry` (a list of names), the "
           "callable returns (tau, values) and the values are logged as tel.<name> columns.");

  m.def(
      "run_campaign",
      [](const std::string& file, const std::string& out_dir, unsigned threads, bool keep_logs,
         const py::object& progress) {
        const campaign::Campaign c = campaign::LoadCampaign(file);
        const campaign::Plan plan = campaign::MakePlan(c);
        campaign::CheckOutputFolder(c, out_dir);
        campaign::ExecuteOptions opt;
        opt.threads = threads;
        opt.keep_logs = keep_logs;
        if (!progress.is_none()) {
          // Called by the writer thread (the calling thread, GIL released) at the start and after
          // every stored run.
          // An exception from the callable propagates and ends the campaign (the stored runs stay).
          opt.progress = [progress](const campaign::Progress& p) {
            py::gil_scoped_acquire gil;
            py::dict d;
            d["done"] = p.done;
            d["total"] = p.total;
            d["done_before"] = p.done_before;
            d["failures"] = p.failures;
            d["elapsed_s"] = p.elapsed_s;
            progress(d);
          };
        }
        campaign::Outcome o;
        {
          py::gil_scoped_release release;
          o = campaign::Execute(c, plan, out_dir, opt);
          if (!o.interrupted) campaign::WriteSummaryFiles(out_dir, campaign::ReadSummary(out_dir));
        }
        py::dict d;
        d["total"] = o.total;
        d["done_before"] = o.done_before;
        d["done_now"] = o.done_now;
        d["failures"] = o.failures;
        d["interrupted"] = o.interrupted;
        d["threads"] = o.threads;
        d["database"] = campaign::DatabasePath(out_dir).string();
        return d;
      },
      py::arg("file"), py::arg("out_dir"), py::arg("threads") = 0u, py::arg("keep_logs") = false,
      py::arg("progress") = py::none(),
      "Runs (or resumes) a campaign file into out_dir as `uvtrack campaign FILE --out DIR -q --no-plots` does: "
      "campaign.sqlite, summary.md, summary.json. `progress`, when given, is called at the start and after every "
      "stored run with "
      "a dict (done, total, done_before, failures, elapsed_s). Returns the outcome as a dict; "
      "read_campaign(out_dir) reads the runs.");

  py::class_<Run, std::shared_ptr<Run>>(m, "Run", "A finished run: status, log columns (numpy views), metrics.")
      .def_property_readonly("status", [](const Run& r) { return std::string(sim::ToString(r.result.status)); })
      .def_property_readonly("reason", [](const Run& r) { return r.result.reason; })
      .def_property_readonly("t_end", [](const Run& r) { return r.result.t_end; })
      .def_property_readonly("steps", [](const Run& r) { return r.result.steps; })
      .def_property_readonly("controller", [](const Run& r) { return r.summary.controller; })
      .def_property_readonly("columns", [](const Run& r) { return r.result.log.names(); })
      .def("column", &uvtrack::python::ColumnView, py::arg("name"),
           "One log column as a read-only numpy array viewing the run's memory (no copy).")
      .def_property_readonly("log",
                             [](const std::shared_ptr<Run>& r) {
                               py::dict d;
                               for (const auto& n : r->result.log.names()) d[py::str(n)] = uvtrack::python::ColumnView(r, n);
                               return d;
                             },
                             "Every log column: a dict of read-only numpy views (no copy).")
      .def_property_readonly("metrics",
                             [](const Run& r) {
                               py::dict d;
                               for (const auto& mt : r.summary.metrics) d[py::str(mt.name)] = mt.value;
                               return d;
                             },
                             "The standard metrics over the scenario's metric window (docs/metrics.md); NaN when "
                             "undefined, empty when a diverged run ended before the window.")
      .def_property_readonly("events", [](const Run& r) {
        py::list l;
        for (const auto& e : r.summary.events) {
          py::dict d;
          d["t"] = e.t;
          d["event"] = e.event;
          d["fault"] = e.fault;
          d["type"] = e.type;
          d["target"] = e.target;
          d["description"] = e.description;
          l.append(d);
        }
        return l;
      });
}
