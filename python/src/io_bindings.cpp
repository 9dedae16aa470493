// SPDX-License-Identifier: GPL-2.0-or-later
// sift._sift: reading and writing the files the CLI reads and writes, through sift::io (so the
// same formats, the same checks and the same one-line messages).
#include <pybind11/stl.h>

#include <string>
#include <utility>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "sift/io/signal.hpp"
#include "sift/io/writers.hpp"

namespace sift::python {
namespace {

py::dict read(const std::string& path, std::optional<double> sample_rate, bool allow_nonfinite) {
  io::ReadOptions o;
  o.sample_rate = sample_rate;
  o.allow_nonfinite = allow_nonfinite;
  io::Signal s;
  {
    py::gil_scoped_release release;
    s = io::read_signal(path, o);
  }
  py::list channels;
  for (auto& c : s.channels) channels.append(vector_array(std::move(c)));
  py::dict out;
  out["path"] = s.path;
  out["format"] = s.format;
  out["sample_rate"] = s.sample_rate;
  out["names"] = s.channel_names;
  out["channels"] = channels;
  out["metadata"] = s.metadata;
  out["start_time"] = s.start_time;
  return out;
}

void write(const std::string& path, const std::vector<std::string>& names,
           const std::vector<py::handle>& columns, double sample_rate, bool nan_is_missing,
           const std::string& command_line) {
  if (names.size() != columns.size()) throw std::invalid_argument("write: one name per column");
  io::Table t;
  t.names = names;
  t.nan_is_missing = nan_is_missing;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const py::array a = py::array::ensure(columns[c]);
    if (!a || a.ndim() != 1) {
      throw std::invalid_argument("write: column " + names[c] + " is not a 1-D array");
    }
    const Doubles d = Doubles::ensure(a);
    if (!t.columns.empty() && static_cast<std::size_t>(d.size()) != t.columns.front().size()) {
      throw std::invalid_argument("write: column " + names[c] + " has " + std::to_string(d.size()) +
                                  " rows, " + names.front() + " " +
                                  std::to_string(t.columns.front().size()));
    }
    t.columns.emplace_back(d.data(), d.data() + d.size());
  }
  const io::Provenance p{.command_line = command_line, .parameters = {}};
  py::gil_scoped_release release;
  io::write_table(path, t, p, sample_rate);
}

}  // namespace

void bind_io(py::module_& m) {
  m.def("read", &read, py::arg("path"), py::arg("sample_rate"), py::arg("allow_nonfinite"));
  m.def("write", &write, py::arg("path"), py::arg("names"), py::arg("columns"),
        py::arg("sample_rate"), py::arg("nan_is_missing"), py::arg("command_line"));
}

}  // namespace sift::python
