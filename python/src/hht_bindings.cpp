// SPDX-License-Identifier: GPL-2.0-or-later
// sift._sift: EMD and its ensembles through the CLI's decomposition settings (so the same
// defaults and the same bits as `sift emd`), instantaneous attributes, Hilbert and marginal
// spectra and dominant-frequency tracks. The GIL is released while the libraries compute.
#include <Eigen/Core>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "options.hpp"
#include "pipeline/budget.hpp"
#include "pipeline/decompose.hpp"
#include "sift/hht/emd.hpp"
#include "sift/hht/instantaneous.hpp"
#include "sift/hht/spectrum.hpp"

namespace sift::python {
namespace {

using cli::EmdArgs;
using cli::SpectrumArgs;

const Setters<EmdArgs>& emd_setters() {
  static const Setters<EmdArgs> s = {
      {"method", field(&EmdArgs::method)},
      {"preset", field(&EmdArgs::preset)},
      {"max_imfs", ranged<EmdArgs>("--max-imfs", std::size_t{0}, cli::kMaxImfs,
                                   [](EmdArgs& a, std::size_t v) { a.max_imfs = v; })},
      {"max_siftings", ranged<EmdArgs>("--max-siftings", 1U, cli::kMaxSiftings,
                                       [](EmdArgs& a, unsigned v) { a.max_siftings = v; })},
      {"stop", field(&EmdArgs::stop)},
      {"spline", field(&EmdArgs::spline)},
      {"boundary", field(&EmdArgs::boundary)},
      {"mask", field(&EmdArgs::mask)},
      {"mask_phases", field(&EmdArgs::mask_phases)},
      {"mask_amplitude", field(&EmdArgs::mask_amplitude)},
      {"mask_refinements", field(&EmdArgs::mask_refinements)},
      {"mask_rule", field(&EmdArgs::mask_rule)},
      {"ensemble", ranged<EmdArgs>("--ensemble", std::size_t{1}, cli::kMaxEnsemble,
                                   [](EmdArgs& a, std::size_t v) { a.ensemble = v; })},
      {"noise", ranged<EmdArgs>("--noise", 0.0, 100.0, [](EmdArgs& a, double v) { a.noise = v; })},
      {"seed", field(&EmdArgs::seed)},
      {"threads", ranged<EmdArgs>("--threads", std::size_t{0}, cli::kMaxThreads,
                                  [](EmdArgs& a, std::size_t v) { a.threads = v; })},
  };
  return s;
}

const Setters<SpectrumArgs>& spectrum_setters() {
  static const Setters<SpectrumArgs> s = {
      {"method", field(&SpectrumArgs::if_method)},
      {"bins", field(&SpectrumArgs::bins)},
      {"fmin", field(&SpectrumArgs::fmin)},
      {"fmax", field(&SpectrumArgs::fmax)},
      {"log", field(&SpectrumArgs::log)},
      {"value", field(&SpectrumArgs::value)},
      {"decimate", field(&SpectrumArgs::decimate)},
      {"keep_unreliable", field(&SpectrumArgs::keep_unreliable)},
      {"spread", field(&SpectrumArgs::spread)},
  };
  return s;
}

// The defaults of EmdArgs, for the docstrings and sift.emd_defaults().
py::dict emd_defaults() {
  const EmdArgs a;
  py::dict d;
  d["method"] = a.method;
  d["preset"] = a.preset;
  d["ensemble"] = a.ensemble;
  d["noise"] = a.noise;
  d["seed"] = a.seed;
  d["threads"] = a.threads;
  d["mask_phases"] = a.mask_phases;
  d["mask_amplitude"] = a.mask_amplitude;
  d["mask_refinements"] = a.mask_refinements;
  return d;
}

// IMFs K x n (C order) as the n x K column-major matrix the library takes: the same memory.
Eigen::Map<const Eigen::MatrixXd> imf_matrix(const Doubles& m) {
  return {m.data(), m.shape(1), m.shape(0)};
}

// A K x n view of an n x K column-major matrix held by `owner`.
template <class Owner>
py::array imf_rows(const std::shared_ptr<Owner>& owner, const Eigen::MatrixXd& m) {
  return view<double>(owner, m.data(), {m.cols(), m.rows()}, {m.rows(), 1});
}

py::dict emd(const py::handle& x_in, double fs, const py::handle& rpm_in, const py::dict& kwargs) {
  EmdArgs a;
  apply(a, kwargs, emd_setters(), "sift.emd");
  const Doubles x = signal_of(x_in, "x", 1);
  (void)rate_of(fs);
  std::optional<Doubles> rpm;
  if (!rpm_in.is_none()) rpm = signal_of(rpm_in, "rpm", 1);
  cli::check_decomposition_memory(static_cast<std::size_t>(x.size()), a, "x");
  const cli::Globals quiet{.quiet = true, .command_line = {}};
  auto d = std::make_shared<hht::Decomposition>();
  double seconds = 0.0;
  {
    py::gil_scoped_release release;
    const std::span<const double> r = rpm ? span_of(*rpm) : std::span<const double>{};
    const auto t0 = std::chrono::steady_clock::now();
    *d = cli::decompose(span_of(x), a, quiet, fs, r);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  py::dict out;
  out["imfs"] = imf_rows(d, d->imfs);
  out["residue"] = view<double>(d, d->residual.data(), {d->residual.size()}, {1});
  nlohmann::json summary = cli::decomposition_summary(*d);
  summary["elapsed_s"] = seconds;  // the decomposition alone, as sift emd --summary times it
  out["summary"] = summary.dump();
  return out;
}

py::tuple instantaneous(const py::handle& imfs_in, double fs, const std::string& method) {
  const Doubles m = matrix_of(imfs_in, "imfs");
  SpectrumArgs s;
  s.if_method = method;
  const hht::InstantaneousOptions o = cli::instantaneous_options(s, rate_of(fs));
  auto inst = std::make_shared<hht::Instantaneous>();
  {
    py::gil_scoped_release release;
    *inst = hht::instantaneous(imf_matrix(m), o);
  }
  return py::make_tuple(imf_rows(inst, inst->amplitude), imf_rows(inst, inst->frequency));
}

// The Hilbert spectrum of IMFs with the CLI's spectrum settings (sift hht).
hht::HilbertSpectrum spectrum_of(const Doubles& m, double fs, const py::dict& kwargs) {
  SpectrumArgs s;
  apply(s, kwargs, spectrum_setters(), "sift.hilbert_spectrum");
  const auto io = cli::instantaneous_options(s, rate_of(fs));
  const auto so = cli::spectrum_options(s, static_cast<std::size_t>(m.shape(1)));
  py::gil_scoped_release release;
  return hht::hilbert_spectrum(hht::instantaneous(imf_matrix(m), io), so);
}

py::tuple hilbert_spectrum(const py::handle& imfs_in, double fs, const py::dict& kwargs) {
  const Doubles m = matrix_of(imfs_in, "imfs");
  const hht::HilbertSpectrum h = spectrum_of(m, fs, kwargs);
  auto dense = std::make_shared<fft::RowMatrix<double>>(h.dense());
  // steps x bins row-major, seen as bins x steps (frequency down, time across, as scipy's).
  py::array map =
      view<double>(dense, dense->data(), {dense->cols(), dense->rows()}, {1, dense->cols()});
  return py::make_tuple(vector_array(std::vector<double>(h.times)), vector_array(h.grid.centres()),
                        map);
}

py::tuple marginal(const py::handle& imfs_in, double fs, const py::dict& kwargs) {
  const Doubles m = matrix_of(imfs_in, "imfs");
  hht::MarginalSpectrum ms = hht::marginal_spectrum(spectrum_of(m, fs, kwargs));
  return py::make_tuple(vector_array(std::move(ms.freqs)), vector_array(std::move(ms.values)));
}

py::dict dominant(const py::handle& imfs_in, double fs, double fmin, double fmax,
                  double jump_penalty, std::size_t max_jump, const py::dict& kwargs) {
  const Doubles m = matrix_of(imfs_in, "imfs");
  const hht::HilbertSpectrum h = spectrum_of(m, fs, kwargs);
  hht::DominantTrackOptions o;
  o.band = {fmin, fmax};
  o.jump_penalty = jump_penalty;
  o.max_jump = max_jump;
  hht::RidgeTrack t;
  {
    py::gil_scoped_release release;
    t = hht::dominant_track(h, o);
  }
  py::dict out;
  out["time_s"] = vector_array(std::move(t.times));
  out["freq_hz"] = vector_array(std::move(t.freqs));
  out["value"] = vector_array(std::move(t.values));
  out["imf"] = vector_array(std::move(t.imf));
  return out;
}

}  // namespace

void bind_hht(py::module_& m) {
  m.def("emd_defaults", &emd_defaults);
  m.def("emd", &emd, py::arg("x"), py::arg("fs"), py::arg("rpm"), py::arg("options"));
  m.def("instantaneous", &instantaneous, py::arg("imfs"), py::arg("fs"), py::arg("method"));
  m.def("hilbert_spectrum", &hilbert_spectrum, py::arg("imfs"), py::arg("fs"), py::arg("options"));
  m.def("marginal", &marginal, py::arg("imfs"), py::arg("fs"), py::arg("options"));
  m.def("dominant", &dominant, py::arg("imfs"), py::arg("fs"), py::arg("fmin"), py::arg("fmax"),
        py::arg("jump_penalty"), py::arg("max_jump"), py::arg("options"));
}

}  // namespace sift::python
