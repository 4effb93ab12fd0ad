// Internal: Kasdin fractional-integration filter by FFT convolution, with cached plans and
// buffers so that many series of the same length cost no new allocations.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <complex>
#include <cstddef>
#include <span>

namespace allanite::detail {

class KasdinConvolver {
 public:
  KasdinConvolver() = default;
  KasdinConvolver(const KasdinConvolver&) = delete;
  KasdinConvolver& operator=(const KasdinConvolver&) = delete;
  ~KasdinConvolver();

  // Filters inout in place (from rest); rebuilds plans only when alpha or the length change.
  void apply(double alpha, std::span<double> inout);

 private:
  void prepare(double alpha, std::size_t n);
  void release();

  double alpha_ = 0.0;
  std::size_t n_ = 0;
  std::size_t fft_size_ = 0;
  double* real_ = nullptr;
  void* spec_ = nullptr;    // fftw_complex[fft_size_/2+1]
  void* filter_ = nullptr;  // fftw_complex[fft_size_/2+1], the filter's spectrum / fft_size_
  void* forward_ = nullptr; // fftw_plan
  void* backward_ = nullptr;
};

}  // namespace allanite::detail
