// SPDX-License-Identifier: GPL-2.0-or-later
// The Hilbert spectrum H(f, t) of a set of IMFs (Huang et al. 1998, section 6), its marginal
// spectrum, the instantaneous and band energies, the dominant-frequency track and the
// engine-order view. The spectrum is stored sparsely: each time step keeps only the cells the
// IMFs fall in (K entries per step without decimation), so a long signal costs O(n K), not
// O(n bins). The scaling of every quantity is in docs/conventions-hht.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sift/fft/types.hpp"
#include "sift/hht/instantaneous.hpp"

namespace sift::hht {

enum class FrequencyScale { linear, log };

/// What a cell holds: the instantaneous energy a^2 / 2 (the mean square of a tone of
/// amplitude a) or the amplitude a, averaged over the samples of the time step.
enum class SpectrumValue { energy, amplitude };

/// "linear", "log"; parse_frequency_scale() is its inverse and throws std::invalid_argument listing
/// the names.
[[nodiscard]] std::string to_string(FrequencyScale v);
[[nodiscard]] FrequencyScale parse_frequency_scale(std::string_view name);
/// "energy", "amplitude"; parse_spectrum_value() is its inverse and throws std::invalid_argument
/// listing the names.
[[nodiscard]] std::string to_string(SpectrumValue v);
[[nodiscard]] SpectrumValue parse_spectrum_value(std::string_view name);

/// `bins` bins between the edges fmin and fmax, equal in width (linear) or in ratio (log).
/// Also used for engine orders (OrderSpectrumOptions), the unit then being orders.
struct FrequencyGrid {
  double fmin = 0.0;       ///< Hz, [0, fmax); (0, fmax) for log
  double fmax = 0.0;       ///< Hz, (fmin, inf); 0 = half the sample rate (see resolved())
  std::size_t bins = 256;  ///< [1, 2^31)
  FrequencyScale scale = FrequencyScale::linear;

  /// Throws std::invalid_argument("hht::FrequencyGrid: <field> = <value> not in ...");
  /// fmax = 0 is accepted (unresolved).
  void validate() const;
  /// This grid with fmax = 0 replaced by sample_rate / 2 (validated).
  [[nodiscard]] FrequencyGrid resolved(double sample_rate) const;
  /// The bin holding f: edges[b] <= f < edges[b + 1], fmax itself in the last bin; -1 when f
  /// is outside [fmin, fmax] or not finite.
  [[nodiscard]] std::ptrdiff_t bin_of(double f) const noexcept;
  /// bins + 1 edges.
  [[nodiscard]] std::vector<double> edges() const;
  /// Bin centres: arithmetic middles (linear) or geometric middles (log).
  [[nodiscard]] std::vector<double> centres() const;
};

struct HilbertSpectrumOptions {
  FrequencyGrid grid{};
  SpectrumValue value = SpectrumValue::energy;
  /// Samples per time step, [1, inf): each step is the mean over a block of this many samples
  /// (the last block may be shorter and is averaged over the samples it has).
  std::size_t decimation = 1;
  /// Samples whose flags have any of these bits contribute nothing; 0 keeps every sample.
  std::uint8_t exclude = kUnreliable;
  /// Spread each sample's value over the bins its instantaneous frequency passes through on
  /// the way to the next sample's (same IMF, both kept), in proportion to the overlap, instead
  /// of putting it all in its own bin: bins finer than the frequency's change per sample then
  /// show a continuous ridge, not dots with holes between them. Totals are unchanged (a part
  /// outside the grid is dropped, as a sample outside it is).
  bool spread = false;
  void validate() const;
};

/// One non-zero cell of a time step, for one IMF.
struct SpectrumEntry {
  std::uint32_t bin = 0;
  std::uint32_t imf = 0;   ///< 0-based column of the decomposition
  double frequency = 0.0;  ///< Hz: the value-weighted mean frequency of the samples merged here
  double value = 0.0;      ///< energy or amplitude (SpectrumValue), mean over the time step
};

/// The sparse Hilbert spectrum: steps x bins, stored column by column (CSR by time step).
struct HilbertSpectrum {
  FrequencyGrid grid;  ///< resolved (fmax > 0)
  SpectrumValue value = SpectrumValue::energy;
  double sample_rate = 1.0;    ///< Hz, of the samples
  std::size_t decimation = 1;  ///< samples per step
  std::size_t samples = 0;     ///< n
  std::size_t imfs = 0;        ///< K
  /// s from the first sample, one per step: the middle of its block, (j D + (D' - 1) / 2) / fs
  /// with D' the block's length.
  std::vector<double> times;
  std::vector<std::size_t> offsets;    ///< steps + 1: step j is entries[offsets[j], offsets[j + 1])
  std::vector<SpectrumEntry> entries;  ///< in each step sorted by (bin, imf)

  [[nodiscard]] std::size_t steps() const noexcept { return times.size(); }
  [[nodiscard]] std::span<const SpectrumEntry> step(std::size_t j) const;
  /// Samples in step j (decimation, or fewer for the last).
  [[nodiscard]] std::size_t block_size(std::size_t j) const noexcept;
  /// Dense steps x bins on the spectrum's own grid (cells summed over IMFs).
  [[nodiscard]] fft::RowMatrix<double> dense() const;
  /// Dense steps x g.bins on another grid, each entry placed by its frequency (exact for
  /// decimation 1; with decimation, the merged entries move as one).
  [[nodiscard]] fft::RowMatrix<double> dense(const FrequencyGrid& g) const;
  /// sum over steps of block_size x (sum of the step's values): for energy, sum_i sum_k a^2/2
  /// over the included samples (docs/conventions-hht.md, "Energy balance").
  [[nodiscard]] double total() const noexcept;
};

/// Accumulates the spectrum of instantaneous attributes (options validated first).
[[nodiscard]] HilbertSpectrum hilbert_spectrum(const Instantaneous& inst,
                                               const HilbertSpectrumOptions& opts = {});

/// The spectrum of a signal of `samples` samples built from its instantaneous attributes given
/// piece by piece, in order: hilbert_spectrum() is one piece holding the whole signal, the
/// block-wise spectrum (blockwise.hpp) one piece per block interior. The steps are those of the
/// whole signal; a step cut by the end of a piece is completed by the next one.
class HilbertSpectrumBuilder {
 public:
  /// Options validated; `imfs` is K, the IMF columns a piece may have.
  HilbertSpectrumBuilder(std::size_t samples, std::size_t imfs, double sample_rate,
                         const HilbertSpectrumOptions& opts);
  /// Adds rows [first, last) of `inst` (at most K columns; fewer leave the other IMFs empty) as
  /// the next last - first samples of the signal. With `spread`, row `last` (when `inst` has
  /// it) is taken as the sample after them. std::invalid_argument for rows outside `inst`, more
  /// columns than K or more samples than remain.
  void add(const Instantaneous& inst, std::size_t first, std::size_t last);
  /// The spectrum, once every sample has been added (std::invalid_argument otherwise); the
  /// builder is spent.
  [[nodiscard]] HilbertSpectrum finish();
  [[nodiscard]] std::size_t steps() const noexcept { return s_.times.size(); }
  /// Room for this many entries in the result.
  void reserve(std::size_t entries) { s_.entries.reserve(entries); }

 private:
  void add_sample(std::uint32_t bin, std::uint32_t imf, double f, double c);

  HilbertSpectrum s_;
  HilbertSpectrumOptions opts_;
  std::vector<double> edges_;         // the grid's edges, for spread
  std::size_t next_ = 0;              // samples added so far
  std::vector<SpectrumEntry> block_;  // the entries of the step being filled
  std::vector<std::ptrdiff_t> last_;  // per IMF: index in block_ of its latest entry, or -1
};

/// Separable Gaussian smoothing for display, standard deviations in steps (rows) and bins
/// (columns), [0, inf); 0 leaves that direction alone. Kernels truncated at 3 sigma and
/// renormalised over the cells inside the map, so a constant map stays constant.
[[nodiscard]] fft::RowMatrix<double> gaussian_smooth(const fft::RowMatrix<double>& map,
                                                     double sigma_steps, double sigma_bins);

/// The marginal Hilbert spectrum as a time mean: value[b] = (1/n) sum_j block_size(j) H(b, j),
/// so for energy its sum over bins is the mean instantaneous energy (multiply by n / fs for
/// Huang's time integral).
struct MarginalSpectrum {
  std::vector<double> freqs;   ///< Hz, bin centres
  std::vector<double> values;  ///< energy or amplitude per bin, time mean
};
[[nodiscard]] MarginalSpectrum marginal_spectrum(const HilbertSpectrum& s);

/// Energy against time: per step the sum of the energy entries whose frequency lies in the
/// band. Throws std::invalid_argument for an amplitude spectrum or a bad band.
[[nodiscard]] std::vector<double> band_energy(const HilbertSpectrum& s, const fft::Band& band);
/// The instantaneous energy per step, sum over all cells (an energy spectrum).
[[nodiscard]] std::vector<double> instantaneous_energy(const HilbertSpectrum& s);

struct DominantTrackOptions {
  fft::Band band{};  ///< Hz; every frequency by default
  /// Ridge continuity: cost per squared bin of jump between steps, in units of ln(energy),
  /// [0, inf); 0 = the largest cell of each step, no continuity.
  double jump_penalty = 0.0;
  /// Truncation of the quadratic jump cost, bins, [0, inf): a jump of more than max_jump bins
  /// costs jump_penalty max_jump^2 (so a real switch of the dominant component is followed
  /// once it pays for itself); 0 = no truncation.
  std::size_t max_jump = 0;
  void validate() const;
};

/// A frequency ridge over time, one point per step (fft::RidgeTrack is its spectrogram
/// counterpart). Steps with nothing in the band have freq NaN, value 0 and imf -1, and break
/// the ridge.
struct RidgeTrack {
  std::vector<double> times;   ///< s
  std::vector<double> freqs;   ///< Hz: value-weighted mean frequency inside the chosen bin
  std::vector<double> values;  ///< the chosen bin's value (sum over IMFs), energy or amplitude
  std::vector<int> imf;        ///< 0-based IMF holding most of that bin's value, or -1
};

/// The track maximising sum_j ln E_j(b_j) - sum_j cost(b_j - b_j-1) (Viterbi over the
/// non-empty bins of each step; O(sum_j C_j C_j-1) for C_j cells per step).
[[nodiscard]] RidgeTrack dominant_track(const HilbertSpectrum& s,
                                        const DominantTrackOptions& opts = {});

struct OrderSpectrumOptions {
  /// Engine orders (f / (rpm / 60)); fmax = 0 is not allowed here.
  FrequencyGrid orders{0.0, 20.0, 200, FrequencyScale::linear};
  double rpm_min = 0.0;       ///< rpm, [0, rpm_max); with rpm_max = 0: the track's range
  double rpm_max = 0.0;       ///< rpm; 0 = the largest rpm of the track
  std::size_t rpm_bins = 50;  ///< [1, 2^31)
  SpectrumValue value = SpectrumValue::energy;
  std::uint8_t exclude = kUnreliable;
  void validate() const;
};

/// The spectrum with frequency in engine orders and time in rpm bins: cell (r, o) is the sum
/// of the contributions (a^2/2 or a) landing in order bin o from the samples whose rpm lies in
/// rpm bin r, divided by the number of those samples (a mean over the dwell in the bin, so a
/// slow sweep and a fast one give the same map). Samples with rpm <= 0 or not finite are left
/// out.
struct OrderSpectrum {
  std::vector<double> rpm;          ///< rpm bin centres
  std::vector<double> orders;       ///< order bin centres
  fft::RowMatrix<double> values;    ///< rpm bins x order bins
  std::vector<std::size_t> counts;  ///< samples per rpm bin
};
/// rpm must have inst.samples() values (std::invalid_argument otherwise).
[[nodiscard]] OrderSpectrum order_spectrum(const Instantaneous& inst, std::span<const double> rpm,
                                           const OrderSpectrumOptions& opts = {});

}  // namespace sift::hht
