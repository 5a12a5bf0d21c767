// What the commands share (bindings.hpp): ehsctl.ScenarioError and the other errors raised to
// Python, output directories, the progress and Ctrl-C of the long calls, a scenario from its
// Python forms (a Scenario, a path, a dict, None) and back to a dict, and results as numpy
// arrays and dicts of columns.
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include "bindings.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/gnuplot.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/scenario_schema.hpp"
#include "ehs/io/summary.hpp"
#include "ehs/io/table.hpp"
#include "python_values.hpp"
#include "scenario_handle.hpp"

namespace ehs::bindings {

// ------------------------------------------------------------------------------ errors

PyObject* g_scenario_error = nullptr;

namespace {

// The message `ehsctl run` prints, without its "ehsctl run: " prefix.
std::string scenario_error_message(const io::ScenarioError& e) {
  const auto& d = e.diagnostics();
  if (d.size() == 1) return "invalid scenario: " + d.front().message();
  std::string out = "invalid scenario (" + std::to_string(d.size()) + " problems):";
  for (const auto& item : d) out += "\n  " + item.message();
  return out;
}

}  // namespace

void raise_scenario_error(const io::ScenarioError& e) {
  py::list diagnostics;
  for (const auto& d : e.diagnostics()) {
    py::dict item;
    item["location"] = d.location;
    item["key"] = d.key;
    item["text"] = d.text;
    diagnostics.append(item);
  }
  py::object err = py::reinterpret_borrow<py::object>(g_scenario_error)(scenario_error_message(e));
  err.attr("diagnostics") = diagnostics;
  PyErr_SetObject(g_scenario_error, err.ptr());
}

[[noreturn]] void raise(PyObject* type, const std::string& message) {
  PyErr_SetString(type, message.c_str());
  throw py::error_already_set();
}

void warn(PyObject* category, const std::string& message) {
  if (PyErr_WarnEx(category, message.c_str(), 1) != 0) throw py::error_already_set();
}

py::module_ import_pandas(const char* what) {
  try {
    return py::module_::import("pandas");
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError)) throw;
    PyErr_Clear();
    PyErr_SetString(PyExc_ImportError, (std::string(what) + " needs pandas, which this python3 cannot import "
                                        "(Debian: python3-pandas; or pip install pandas in a virtual environment)")
                                           .c_str());
    throw py::error_already_set();
  }
}

std::string path_text(py::handle path) {
  return py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
}

void check_output_dir(const std::string& out_dir, bool figures) {
  if (const std::string why = io::why_unwritable_directory(out_dir); !why.empty()) {
    raise(PyExc_OSError, "out_dir " + out_dir + ": " + why);
  }
  if (figures && !io::gnuplot_available()) {
    raise(PyExc_RuntimeError, "the figures need gnuplot, which is not on PATH (Debian: gnuplot-nox; "
                              "scripts/install-deps.sh installs it): install it or pass figures=False");
  }
}

void run_interruptibly(const std::function<void(const std::atomic<bool>& cancel)>& work,
                       const std::function<void()>& tick) {
  std::atomic<bool> cancel{false};
  std::atomic<bool> done{false};
  std::exception_ptr error;
  bool interrupted = false;
  {
    const py::gil_scoped_release no_gil;
    std::thread worker([&] {
      try {
        work(cancel);
      } catch (...) {
        error = std::current_exception();
      }
      done = true;
    });
    int ticks = 0;
    while (!done) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (interrupted) continue;
      const py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;  // the KeyboardInterrupt stays set on this thread
        cancel = true;
        continue;
      }
      if (tick && ++ticks % 5 == 0) tick();  // every 0.1 s
    }
    worker.join();
  }
  if (!interrupted && !error && tick) tick();
  if (interrupted) throw py::error_already_set();
  if (error) std::rethrow_exception(error);
}

// ------------------------------------------------------------------------------ scenarios

const io::FieldSpec& field_by_full_key(const std::string& key) {
  const auto dot = key.find('.');
  const io::FieldSpec* f = dot == std::string::npos ? io::find_field("", key)
                                                    : io::find_field(key.substr(0, dot), key.substr(dot + 1));
  if (f == nullptr) {
    std::vector<std::string> names;
    for (const auto& spec : io::scenario_fields()) names.push_back(spec.full_key());
    const std::vector<std::string_view> views(names.begin(), names.end());
    const std::string guess = io::closest_match(key, views);
    throw py::key_error(key + ": no such scenario key" +
                        (guess.empty() ? std::string("; see ehsctl.scenario_keys()") : " (did you mean " + guess + "?)"));
  }
  return *f;
}

py::dict scenario_dict(const Scenario& s) {
  py::dict out;
  for (const auto& f : io::scenario_fields()) {
    py::object value = to_python(f.get(s));
    if (f.section.empty()) {
      out[py::str(std::string(f.key))] = value;
      continue;
    }
    const py::str section(std::string(f.section));
    if (!out.contains(section)) out[section] = py::dict();
    out[section].cast<py::dict>()[py::str(std::string(f.key))] = value;
  }
  return out;
}

bool same_scenario(const Scenario& a, const Scenario& b) {
  for (const auto& f : io::scenario_fields()) {
    if (f.get(a) != f.get(b)) return false;
  }
  return true;
}

std::string controller_name(const Scenario& s) {
  return std::get<std::string>(io::find_field("controller", "type")->get(s));
}

std::string scenario_repr(const ScenarioHandle& h) {
  const Scenario& s = h.scenario();
  std::string out = "<ehsctl.Scenario '" + s.name + "': " + controller_name(s) + ", " +
                    std::string(to_string(s.sim.mode)) + " mode, " + io::toml_text(io::FieldValue(s.sim.duration_s)) +
                    " s, from " + h.source();
  if (!h.overrides().empty()) out += " with " + std::to_string(h.overrides().size()) + " override(s)";
  return out + ">";
}

ScenarioHandle to_scenario(py::handle obj, py::handle overrides) {
  const auto ov = overrides_from(overrides, "overrides");
  if (obj.is_none()) return ScenarioHandle::builtin(ov);
  if (py::isinstance<ScenarioHandle>(obj)) {
    const auto& h = obj.cast<const ScenarioHandle&>();
    return ov.empty() ? h : h.with_overrides(ov);
  }
  if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__")) {
    const py::object path = py::module_::import("os").attr("fspath")(obj);
    if (!py::isinstance<py::str>(path)) raise(PyExc_TypeError, "a scenario path must be a str path");
    return ScenarioHandle::file(path.cast<std::string>(), ov);
  }
  if (py::isinstance<py::dict>(obj)) {
    auto all = overrides_from(obj, "dict");
    all.insert(all.end(), ov.begin(), ov.end());
    return ScenarioHandle::builtin(std::move(all));
  }
  raise(PyExc_TypeError, "a scenario is an ehsctl.Scenario, a path to a TOML file, a dict of keys or None "
                         "(the paper's), got " + py::repr(obj).cast<std::string>());
}

// ------------------------------------------------------------------------------ results

py::array_t<double> to_numpy(std::vector<double>&& v) {
  auto owned = std::make_unique<std::vector<double>>(std::move(v));
  const py::capsule base(owned.get(), [](void* p) { delete static_cast<std::vector<double>*>(p); });
  std::vector<double>* data = owned.release();  // the capsule owns it now
  return py::array_t<double>({static_cast<py::ssize_t>(data->size())}, {static_cast<py::ssize_t>(sizeof(double))},
                             data->data(), base);
}

py::dict metrics_dict(const Metrics& m) {
  return py::module_::import("json").attr("loads")(io::metrics_json(m)).cast<py::dict>();
}

py::dict table_dict(const std::vector<std::string>& names, const std::vector<io::TableRow>& rows) {
  py::dict table;
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::vector<double> numbers;
    std::vector<std::string> texts;
    bool numeric = true;
    for (const io::TableRow& row : rows) {
      const io::TableCell& c = row[i];
      double v = std::nan("");
      std::string text;
      if (const auto* d = std::get_if<double>(&c)) {
        v = *d;
      } else if (const auto* n = std::get_if<std::uint64_t>(&c)) {
        v = static_cast<double>(*n);
      } else if (const auto* s = std::get_if<std::string>(&c)) {
        text = *s;
        const char* end = s->data() + s->size();
        const auto [p, ec] = std::from_chars(s->data(), end, v);
        if (s->empty()) {
          v = std::nan("");
        } else if (ec != std::errc() || p != end) {
          numeric = false;
        }
      }
      numbers.push_back(v);
      texts.push_back(std::move(text));
    }
    if (numeric) {
      table[py::str(names[i])] = to_numpy(std::move(numbers));
    } else {
      table[py::str(names[i])] = py::cast(texts);
    }
  }
  return table;
}

}  // namespace ehs::bindings
