// SPDX-License-Identifier: GPL-2.0-or-later
// sift._sift: the STFT, its inverse, Welch's PSD and the analytic signal, with scipy.signal's
// framing, shapes and scalings (fft::StftOptions::scipy is their definition in C++).
#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "sift/fft/hilbert.hpp"
#include "sift/fft/psd.hpp"
#include "sift/fft/stft.hpp"
#include "sift/fft/window.hpp"

namespace sift::python {
namespace {

using Complex = std::complex<double>;

// scipy's window argument: a name, or (name, parameter) for kaiser (beta) and tukey (alpha);
// periodic, as scipy.signal.get_window(fftbins=True).
fft::WindowSpec window_of(const std::string& name, std::optional<double> parameter) {
  fft::WindowSpec w{.kind = fft::parse_window(name), .symmetry = fft::Symmetry::periodic};
  if (parameter) {
    if (w.kind == fft::Window::kaiser) {
      w.beta = *parameter;
    } else if (w.kind == fft::Window::tukey) {
      w.alpha = *parameter;
    } else {
      throw std::invalid_argument("window: only kaiser (beta) and tukey (alpha) take a parameter");
    }
  }
  w.validate();
  return w;
}

// noverlap (None = nperseg // 2) as the hop, checked as scipy does.
std::size_t hop_of(std::size_t nperseg, std::optional<std::size_t> noverlap) {
  const std::size_t ov = noverlap.value_or(nperseg / 2);
  if (ov >= nperseg) throw std::invalid_argument("noverlap must be less than nperseg");
  return nperseg - ov;
}

fft::Detrend detrend_of(const std::string& d) {
  if (d.empty() || d == "none" || d == "False") return fft::Detrend::none;
  return fft::parse_detrend(d);
}

// The factor scipy's scaling='psd' applies over 'spectrum': sum(w) / sqrt(fs sum(w^2)).
double psd_factor(const fft::WindowSpec& w, std::size_t n, double fs) {
  const fft::WindowFactors f = fft::window_factors(fft::make_window(w, n));
  return f.sum / std::sqrt(fs * f.sum_squares);
}

fft::StftOptions stft_options(double fs, const std::string& window,
                              std::optional<double> window_parameter, std::size_t nperseg,
                              std::optional<std::size_t> noverlap, std::optional<std::size_t> nfft,
                              const std::string& detrend, const std::string& boundary,
                              bool padded) {
  fft::StftOptions o = fft::StftOptions::scipy(nperseg, rate_of(fs));
  o.window = window_of(window, window_parameter);
  o.hop_size = hop_of(nperseg, noverlap);
  o.nfft = nfft.value_or(0);
  o.detrend = detrend_of(detrend);
  if (boundary == "none") {
    o.center = false;
  } else {
    o.padding = boundary == "even" ? fft::Padding::reflect : fft::parse_padding(boundary);
  }
  o.pad_end = padded;
  o.validate();
  return o;
}

py::tuple stft(const py::handle& x_in, double fs, const std::string& window,
               std::optional<double> window_parameter, std::size_t nperseg,
               std::optional<std::size_t> noverlap, std::optional<std::size_t> nfft,
               const std::string& detrend, const std::string& boundary, bool padded,
               const std::string& scaling) {
  const Doubles x = signal_of(x_in, "x");
  const fft::StftOptions o = stft_options(fs, window, window_parameter, nperseg, noverlap, nfft,
                                          detrend, boundary, padded);
  if (scaling != "spectrum" && scaling != "psd") {
    throw std::invalid_argument("scaling '" + scaling + "': use spectrum or psd");
  }
  auto s = std::make_shared<fft::Spectrogram>();
  {
    py::gil_scoped_release release;
    *s = fft::stft(span_of(x), o);
    if (scaling == "psd") s->values *= psd_factor(o.window, o.frame_size, fs);
  }
  // frames x bins row-major, seen as scipy's bins x frames.
  py::array z = view<Complex>(s, s->values.data(), {s->values.cols(), s->values.rows()},
                              {1, s->values.cols()});
  return py::make_tuple(vector_array(std::vector<double>(s->freqs)),
                        vector_array(std::vector<double>(s->times)), z);
}

py::tuple istft(const py::array_t<Complex, py::array::f_style | py::array::forcecast>& z, double fs,
                const std::string& window, std::optional<double> window_parameter,
                std::size_t nperseg, std::optional<std::size_t> noverlap,
                std::optional<std::size_t> nfft, bool boundary) {
  if (z.ndim() != 2) throw std::invalid_argument("Zxx: a 2-D array (frequencies x frames)");
  fft::StftOptions o = stft_options(fs, window, window_parameter, nperseg, noverlap, nfft, "",
                                    boundary ? "zeros" : "none", false);
  if (static_cast<std::size_t>(z.shape(0)) != o.bins()) {
    throw std::invalid_argument("Zxx: " + std::to_string(z.shape(0)) +
                                " frequencies, nfft / 2 + 1 = " + std::to_string(o.bins()) +
                                " expected");
  }
  fft::Spectrogram s;
  // Fortran-order bins x frames is the row-major frames x bins the library takes.
  s.values = Eigen::Map<const fft::RowMatrix<Complex>>(z.data(), z.shape(1), z.shape(0));
  std::vector<double> x;
  {
    py::gil_scoped_release release;
    x = fft::istft(s, o);
  }
  std::vector<double> t(x.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) / fs;
  return py::make_tuple(vector_array(std::move(t)), vector_array(std::move(x)));
}

py::tuple welch(const py::handle& x_in, double fs, const std::string& window,
                std::optional<double> window_parameter, std::size_t nperseg,
                std::optional<std::size_t> noverlap, std::optional<std::size_t> nfft,
                const std::string& detrend, const std::string& scaling,
                const std::string& average) {
  const Doubles x = signal_of(x_in, "x");
  fft::WelchOptions o;
  o.segment_size = nperseg;
  o.hop_size = hop_of(nperseg, noverlap);
  o.nfft = nfft.value_or(0);
  o.window = window_of(window, window_parameter);
  o.detrend = detrend_of(detrend);
  o.sample_rate = rate_of(fs);
  o.average = fft::parse_average(average);
  o.validate();
  if (scaling != "density" && scaling != "spectrum") {
    throw std::invalid_argument("scaling '" + scaling + "': use density or spectrum");
  }
  fft::AveragedSpectrum a;
  {
    py::gil_scoped_release release;
    a = fft::welch(span_of(x), o,
                   scaling == "density" ? fft::SpectrumScaling::psd : fft::SpectrumScaling::power);
  }
  return py::make_tuple(vector_array(std::move(a.freqs)), vector_array(std::move(a.values)));
}

py::array hilbert(const py::handle& x_in) {
  const Doubles x = signal_of(x_in, "x");
  std::vector<Complex> z;
  {
    py::gil_scoped_release release;
    z = fft::analytic_signal(span_of(x));
  }
  return vector_array(std::move(z));
}

}  // namespace

void bind_fft(py::module_& m) {
  m.def("stft", &stft, py::arg("x"), py::arg("fs"), py::arg("window"), py::arg("window_parameter"),
        py::arg("nperseg"), py::arg("noverlap"), py::arg("nfft"), py::arg("detrend"),
        py::arg("boundary"), py::arg("padded"), py::arg("scaling"));
  m.def("istft", &istft, py::arg("Zxx"), py::arg("fs"), py::arg("window"),
        py::arg("window_parameter"), py::arg("nperseg"), py::arg("noverlap"), py::arg("nfft"),
        py::arg("boundary"));
  m.def("welch", &welch, py::arg("x"), py::arg("fs"), py::arg("window"),
        py::arg("window_parameter"), py::arg("nperseg"), py::arg("noverlap"), py::arg("nfft"),
        py::arg("detrend"), py::arg("scaling"), py::arg("average"));
  m.def("hilbert", &hilbert, py::arg("x"));
}

}  // namespace sift::python
