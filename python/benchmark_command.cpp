// ehsctl.benchmark(): every law tuned alike on every task, scored on held-out plants, as
// `ehsctl benchmark` runs it (ehs/tune/benchmark.hpp); returns summary.json's document.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "ehs/io/checkpoint.hpp"
#include "ehs/io/montecarlo.hpp"
#include "ehs/tune/benchmark.hpp"
#include "python_values.hpp"
#include "scenario_handle.hpp"

namespace ehs::bindings {

namespace fs = std::filesystem;

namespace {

// A task: a path (a directory: its *.toml in name order) or a Scenario object.
void add_tasks(py::handle item, py::handle overrides, std::vector<tune::BenchmarkTask>& tasks) {
  if (py::isinstance<py::str>(item) || py::hasattr(item, "__fspath__")) {
    const fs::path p = path_text(item);
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> files;
      try {
        files = tune::suite_files(p);
      } catch (const std::runtime_error& e) {
        raise(PyExc_OSError, e.what());
      }
      if (files.empty()) raise(PyExc_ValueError, "tasks: " + p.string() + " holds no task (*.toml)");
      for (const auto& f : files) add_tasks(py::str(f.string()), overrides, tasks);
      return;
    }
    const ScenarioHandle h = to_scenario(item, overrides);
    tasks.push_back({p.stem().string(), h.scenario(), h.source()});
    return;
  }
  const ScenarioHandle h = to_scenario(item, overrides);
  tasks.push_back({h.scenario().name, h.scenario(), h.source()});
}

}  // namespace

py::dict benchmark(py::handle tasks_obj, py::handle overrides, py::handle laws, std::size_t max_evals,
                   std::size_t robust, std::size_t held_out, unsigned threads, std::uint64_t seed,
                   const std::string& out_dir, bool resume, bool figures, py::object progress) {
  if (out_dir.empty()) raise(PyExc_ValueError, "out_dir must name a directory, got an empty string");
  tune::BenchmarkOptions o;
  if (tasks_obj.is_none()) {
    add_tasks(py::str("scenarios/benchmark"), overrides, o.tasks);
  } else if (py::isinstance<py::str>(tasks_obj) || py::hasattr(tasks_obj, "__fspath__") ||
             !py::isinstance<py::sequence>(tasks_obj)) {
    add_tasks(tasks_obj, overrides, o.tasks);
  } else {
    for (const auto item : tasks_obj.cast<py::sequence>()) add_tasks(item, overrides, o.tasks);
  }
  try {
    if (!laws.is_none()) {
      for (const auto law : laws.cast<py::sequence>()) o.laws.push_back(parse_controller_type(law.cast<std::string>()));
    }
    o.max_evals = max_evals;
    o.robust = robust;
    o.held_out = held_out;
    o.threads = threads;
    o.seed = seed;
    o.out_dir = out_dir;
    o.resume = resume;
    o.figures = figures;
    tune::check_benchmark(o);  // an ArgumentError's what() is Python's spelling
  } catch (const std::invalid_argument& e) {
    raise(PyExc_ValueError, e.what());
  }
  if (!resume) check_output_dir(out_dir, figures);
  const std::size_t cells = o.tasks.size() * (o.laws.empty() ? ControllerType::all().size() : o.laws.size());
  Progress shown(progress, cells, "cell");
  std::atomic<std::size_t> done{0};
  tune::BenchmarkResult r;
  try {
    run_interruptibly([&](const std::atomic<bool>& cancel) {
      o.progress = [&](std::size_t n, std::size_t) { done = n; };
      o.cancel = &cancel;
      r = tune::run_benchmark(o);
    }, [&] { shown.show(done.load()); });
    shown.close();
  } catch (const io::DirectoryLocked& e) {
    raise(PyExc_BlockingIOError, e.what());
  } catch (const io::OutputDirUnusable& e) {
    raise(PyExc_OSError, e.what());
  } catch (const std::invalid_argument& e) {
    raise(PyExc_ValueError, e.what());
  } catch (const std::runtime_error& e) {
    raise(PyExc_OSError, e.what());
  }
  // summary.json's document, name for name, with the table as text and where the files are.
  py::dict out = to_python(r.summary);
  out["table_md"] = r.table_md;
  out["out_dir"] = out_dir;
  out["resumed_cells"] = r.resumed_cells;
  return out;
}

}  // namespace ehs::bindings
