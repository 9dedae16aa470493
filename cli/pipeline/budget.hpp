// SPDX-License-Identifier: GPL-2.0-or-later
// What the commands' options may ask for. Two kinds of limit keep a wrong value from swapping
// the machine, dying in the allocator or running for days:
//   - fixed bounds on single options (declared with the option: a Range check, or here when the
//     bound is shared), each well above what any documented use needs;
//   - memory estimates where the size depends on several values (an STFT's frames x bins, an
//     ensemble's members x samples, a picture's pixels), made before anything is allocated and
//     refused above the --max-memory limit (sift::io::check_memory) with a message that names
//     the options and their values.
// The estimates count the large buffers a command holds at once (the result, its copies for the
// table, the picture and the file) and round up; docs/cli.md ("Limits") lists them.
#pragma once

#include <cstddef>
#include <string>

#include "pipeline/decompose.hpp"
#include "sift/fft/stft.hpp"

namespace sift::cli {

/// Samples-like options (--frame, --hop, --overlap, --nfft, --segment, --decimate): the FFT
/// library's own bound, 2^31 - 1.
inline constexpr std::size_t kMaxLength = (std::size_t{1} << 31) - 1;
/// Siftings of one IMF (--max-siftings, --stop fixed:N / snumber:S / fixh:S): emd.m's cap is
/// 2000, PyEMD's 1000; sifting 10 000 times is already far past any stop rule's use.
inline constexpr unsigned kMaxSiftings = 10000;
/// --max-imfs: an EMD gives at most about log2(n) IMFs, 63 for any signal that fits in memory.
inline constexpr std::size_t kMaxImfs = 100;
/// --ensemble: 100 is the usual size, a few thousand the largest in the literature.
inline constexpr std::size_t kMaxEnsemble = 100000;
/// --threads (0 = all cores).
inline constexpr std::size_t kMaxThreads = 1024;
/// --bins, --order-bins, --rpm-bins, --max-jump.
inline constexpr std::size_t kMaxBins = std::size_t{1} << 20;

/// The IMFs a decomposition of n samples will hold at most (the automatic count, or
/// --max-imfs, or one per mask).
[[nodiscard]] std::size_t imf_bound(std::size_t n, const EmdArgs& a);

/// Bytes an EMD-family decomposition of n samples needs as `a` asks: the IMFs, each worker's
/// scratch, an ensemble's running sums and CEEMDAN's per-member noise, and the output table.
[[nodiscard]] double decomposition_bytes(std::size_t n, const EmdArgs& a);
/// Refuses (sift::io::Error) a decomposition over the memory limit, naming the method,
/// --ensemble and --threads and the input (`input`: its path).
void check_decomposition_memory(std::size_t n, const EmdArgs& a, const std::string& input);

/// Bytes of the Hilbert spectrum of n samples: the instantaneous attributes, the sparse
/// spectrum and `dense_maps` dense steps x bins copies (the map, its smoothing, the table and
/// the picture a command makes of it).
[[nodiscard]] double hilbert_bytes(std::size_t n, std::size_t imfs, const SpectrumArgs& s,
                                   double dense_maps);
/// Refuses a Hilbert spectrum over the memory limit, naming --bins and --decimate.
void check_hilbert_memory(std::size_t n, const EmdArgs& e, const SpectrumArgs& s,
                          double dense_maps);

/// Refuses a block-wise Hilbert spectrum of n samples over the memory limit: one extended block
/// of `extended` samples through the decomposition and its instantaneous attributes, and the
/// whole signal's sparse spectrum with `dense_maps` dense copies.
void check_blockwise_memory(std::size_t n, std::size_t extended, const EmdArgs& e,
                            const SpectrumArgs& s, double dense_maps);

/// Bytes of an STFT of n samples with `o`: the frames x bins complex spectrogram, `real_maps`
/// real frames x bins copies of it, and the frame buffers and FFT plan.
[[nodiscard]] double stft_bytes(std::size_t n, const fft::StftOptions& o, double real_maps);
/// Refuses an STFT over the memory limit; `options` names the options that set its size,
/// e.g. "--frame 1024 --hop 1 --nfft 1024".
void check_stft_memory(std::size_t n, const fft::StftOptions& o, double real_maps,
                       const std::string& options);

/// Refuses a table of rows x columns numbers held `copies` times over the memory limit.
void check_table_memory(double rows, double columns, double copies, const std::string& what,
                        const std::string& hint);

}  // namespace sift::cli
