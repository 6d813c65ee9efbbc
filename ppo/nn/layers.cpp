#include "ppo/nn/layers.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "ppo/nn/conv_onednn.h"
#include "util/eigen.h"
#include <omp.h>

namespace kerb::nn {
namespace {

template <class T>
using RowMap = Eigen::Map<Mat<T>>;
template <class T>
using VecMap = Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 1>>;

// Orthogonal init (Saxe et al.; torch.nn.init.orthogonal_): QR of a Gaussian matrix, sign-fixed,
// scaled by gain, for a (rows, cols) weight.
template <class T>
void orthogonal(T* w, int rows, int cols, double gain, std::mt19937_64& rng) {
  std::normal_distribution<double> nd(0.0, 1.0);
  const bool tall = rows >= cols;
  Eigen::MatrixXd a(tall ? rows : cols, tall ? cols : rows);
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) a(i, j) = nd(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(a.rows(), a.cols());
  const Eigen::MatrixXd r = qr.matrixQR();
  for (int j = 0; j < q.cols(); ++j)
    if (r(j, j) < 0) q.col(j) *= -1;
  if (!tall) q.transposeInPlace();
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) w[i * cols + j] = static_cast<T>(gain * q(i, j));
}

// PyTorch's default for Linear and Conv2d: kaiming_uniform(a = sqrt(5)) for the weight, which is
// U(-1/sqrt(fan_in), 1/sqrt(fan_in)), and the same bound for the bias.
template <class T>
void torch_default(T* w, std::size_t nw, T* b, std::size_t nb, int fan_in, std::mt19937_64& rng) {
  const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
  std::uniform_real_distribution<double> ud(-bound, bound);
  for (std::size_t i = 0; i < nw; ++i) w[i] = static_cast<T>(ud(rng));
  for (std::size_t i = 0; i < nb; ++i) b[i] = static_cast<T>(ud(rng));
}

template <class T>
void lecun(T* w, std::size_t nw, T* b, std::size_t nb, int fan_in, double gain, std::mt19937_64& rng) {
  std::normal_distribution<double> nd(0.0, gain / std::sqrt(static_cast<double>(fan_in)));
  for (std::size_t i = 0; i < nw; ++i) w[i] = static_cast<T>(nd(rng));
  for (std::size_t i = 0; i < nb; ++i) b[i] = 0;
}

template <class T>
class Linear final : public Layer<T> {
 public:
  Linear(Shape in, int out) : in_(in.size()), out_(out) {}
  std::string name() const override { return "linear(" + std::to_string(in_) + "->" + std::to_string(out_) + ")"; }
  Shape output_shape() const override { return {out_, 1, 1}; }
  std::size_t num_params() const override { return static_cast<std::size_t>(out_) * in_ + out_; }
  std::size_t num_weights() const override { return static_cast<std::size_t>(out_) * in_; }
  void bind(T* p, T* g) override { p_ = p, g_ = g; }
  void init(InitKind kind, double gain, std::mt19937_64& rng) override {
    if (kind == InitKind::kOrthogonal) {
      orthogonal(p_, out_, in_, gain, rng);
      for (int i = 0; i < out_; ++i) p_[static_cast<std::size_t>(out_) * in_ + i] = 0;
    } else if (kind == InitKind::kLecun) {
      lecun(p_, static_cast<std::size_t>(out_) * in_, p_ + static_cast<std::size_t>(out_) * in_, out_, in_, gain, rng);
    } else {
      torch_default(p_, static_cast<std::size_t>(out_) * in_, p_ + static_cast<std::size_t>(out_) * in_, out_, in_, rng);
    }
  }
  void forward(const Mat<T>& x, Mat<T>& y) override {
    const RowMap<T> w(p_, out_, in_);
    const VecMap<T> b(p_ + static_cast<std::size_t>(out_) * in_, out_);
    y.noalias() = x * w.transpose();
    y.rowwise() += b.transpose();
  }
  void backward(const Mat<T>& x, const Mat<T>&, const Mat<T>& dy, Mat<T>* dx) override {
    RowMap<T> gw(g_, out_, in_);
    VecMap<T> gb(g_ + static_cast<std::size_t>(out_) * in_, out_);
    gw.noalias() += dy.transpose() * x;
    gb += dy.colwise().sum().transpose();
    if (dx) {
      const RowMap<T> w(p_, out_, in_);
      dx->noalias() = dy * w;
    }
  }

 private:
  int in_, out_;
  T* p_ = nullptr;
  T* g_ = nullptr;
};

// The shifted algorithm keeps one row pointer per stride phase in a 16-entry array.
bool can_shift(int k, int s) { return s >= 1 && k % s == 0 && s <= 16; }

}  // namespace

// Shifted where it wastes little: its GEMMs also compute q-1 block rows and columns past the
// output's edge and discard them. Measured with `nn-bench --layers` (both ways in one process): 9%
// waste (8x8/4 on 84x84) and 19% (4x4/2 on 20x20) are 20-30% faster than im2col; 40% (3x3/1 on
// 9x9) is slower.
ConvAlgorithm pick_conv_algorithm(Shape in, int kernel, int stride) {
  constexpr double kMaxShiftWaste = 0.25;
  if (stride < 1 || kernel > in.h || kernel > in.w || !can_shift(kernel, stride)) return ConvAlgorithm::kIm2col;
  const int q = kernel / stride, ho = (in.h - kernel) / stride + 1, wo = (in.w - kernel) / stride + 1;
  const double waste = 1.0 - static_cast<double>(ho) * wo / (static_cast<double>(ho + q - 1) * (wo + q - 1));
  return waste <= kMaxShiftWaste ? ConvAlgorithm::kShifted : ConvAlgorithm::kIm2col;
}

namespace {

// Convolution without padding. Samples are processed in chunks so each chunk is one large GEMM
// (or q*q of them), which runs near GEMM speed where one GEMM per sample (HoWo = 49..400 columns)
// would not. Two algorithms (ConvAlgorithm in layers.h):
//  - im2col: out(O, chunk*HoWo) = W(O, CKK) col(CKK, chunk*HoWo).
//  - shifted (kernel k a multiple of stride s, q = k/s): space-to-depth by s turns the k x k / s
//    convolution into a q x q / 1 one over C*s*s channels on the hp x wp grid of s x s blocks. A
//    q x q / 1 convolution is a sum of q*q GEMMs, one per kernel offset (a, b), and when the outputs
//    are laid out on the block grid's own pitch (sample j at column j*hp*wp, output (oy, ox) at
//    oy*wp + ox), offset (a, b) is the column shift a*wp + b: every GEMM reads the space-to-depth
//    buffer in place and no im2col matrix is built (im2col was ~40% of conv1's time). Columns with
//    ox >= wo or oy >= ho are computed and discarded; in backward their dy is zero.
// Threads: outside a parallel region with several OpenMP threads, the batch is split into one
// contiguous part per thread, each with its own buffers and single-threaded GEMMs (Eigen's own
// threading does not speed up these GEMMs); weight gradients are summed over the parts in thread
// order, so results are deterministic for a given thread count. Inside a parallel region (PPO's
// data-parallel halves) a call runs on its caller's thread.
template <class T>
class Conv2d final : public Layer<T> {
 public:
  static constexpr int kChunk = 16;
  Conv2d(Shape in, int out, int k, int s, ConvAlgorithm algo) : in_(in), o_(out), k_(k), s_(s) {
    ho_ = (in.h - k) / s + 1;
    wo_ = (in.w - k) / s + 1;
    if (ho_ <= 0 || wo_ <= 0) throw std::invalid_argument("conv2d: kernel larger than its input");
    q_ = k_ / s_;
    hp_ = ho_ + q_ - 1;
    wp_ = wo_ + q_ - 1;
    if (algo == ConvAlgorithm::kAuto)
      algo = std::is_same_v<T, float> && onednn_available() ? ConvAlgorithm::kOneDnn : pick_conv_algorithm(in, k, s);
    if (algo == ConvAlgorithm::kOneDnn) {
      if (!std::is_same_v<T, float>) throw std::invalid_argument("conv2d: the oneDNN algorithm computes in float only");
      dnn_ = std::make_unique<OneDnnConv>(in, out, k, s);
      // With fewer than 16 input channels (conv1 on 4 frames) oneDNN's weight gradient has no
      // AVX-512 kernel and runs its AVX2 one: 19.3 ms at batch 128 against the shifted
      // algorithm's 11.0 (`nn-bench --layers`). Through the space-to-depth form (a 2x2 / 1
      // convolution over 64 channels) it has one: 12.1 ms against the shifted algorithm's 15.7 in
      // one nn-bench process. Without that form the backward pass stays Kerb's own.
      dnn_backward_ = in.c >= 16 || onednn_space_to_depth_backward(in, k, s);
      algo = pick_conv_algorithm(in, k, s);
    }
    if (algo == ConvAlgorithm::kShifted && !can_shift(k, s))
      throw std::invalid_argument("conv2d: the shifted algorithm needs a stride (at most 16) that divides the kernel");
    shifted_ = algo == ConvAlgorithm::kShifted;
  }
  std::string name() const override {
    return "conv2d(" + std::to_string(in_.c) + "->" + std::to_string(o_) + ", " + std::to_string(k_) + "x" +
           std::to_string(k_) + "/" + std::to_string(s_) + ")";
  }
  Shape output_shape() const override { return {o_, ho_, wo_}; }
  std::size_t num_params() const override { return wsize() + o_; }
  std::size_t num_weights() const override { return wsize(); }
  void bind(T* p, T* g) override { p_ = p, g_ = g; }
  void init(InitKind kind, double gain, std::mt19937_64& rng) override {
    const int fan_in = in_.c * k_ * k_;
    if (kind == InitKind::kOrthogonal) {
      orthogonal(p_, o_, fan_in, gain, rng);
      for (int i = 0; i < o_; ++i) p_[wsize() + i] = 0;
    } else if (kind == InitKind::kLecun) {
      lecun(p_, wsize(), p_ + wsize(), o_, fan_in, gain, rng);
    } else {
      torch_default(p_, wsize(), p_ + wsize(), o_, fan_in, rng);
    }
  }
  bool can_block_output() const override { return dnn_ && o_ % 16 == 0; }
  bool can_block_input() const override { return dnn_ && dnn_backward_ && in_.c % 16 == 0; }
  void set_blocked(bool input, bool output) override {
    if constexpr (std::is_same_v<T, float>) {
      if (!dnn_) throw std::logic_error("conv2d: only the oneDNN algorithm takes a blocked layout");
      dnn_ = std::make_unique<OneDnnConv>(in_, o_, k_, s_, input, output);
      out_blocked_ = output;
    }
  }
  void forward(const Mat<T>& x, Mat<T>& y) override {
    if constexpr (std::is_same_v<T, float>) {
      if (dnn_) return dnn_->forward(x.data(), static_cast<int>(x.rows()), p_, p_ + wsize(), y.data());
    }
    if (shifted_) regroup_weights();
    for_each_part(x.rows(), [&](Work& w, Eigen::Index n0, int m) {
      if (shifted_) forward_shifted(w, x, y, n0, m);
      else forward_im2col(w, x, y, n0, m);
    });
  }
  void backward(const Mat<T>& x, const Mat<T>&, const Mat<T>& dy, Mat<T>* dx) override {
    if constexpr (std::is_same_v<T, float>) {
      if (dnn_ && dnn_backward_)
        return dnn_->backward(x.data(), dy.data(), static_cast<int>(x.rows()), p_, g_, g_ + wsize(), dx ? dx->data() : nullptr);
      if (out_blocked_) {  // Kerb's own backward reads dy in CHW
        dy_chw_.resize(dy.rows(), dy.cols());
        dnn_->output_to_chw(dy.data(), static_cast<int>(dy.rows()), dy_chw_.data());
        return own_backward(x, dy_chw_, dx);
      }
    }
    own_backward(x, dy, dx);
  }

 private:
  // Kerb's own algorithms' backward pass (im2col or shifted), dy in CHW.
  void own_backward(const Mat<T>& x, const Mat<T>& dy, Mat<T>* dx) {
    if (shifted_) regroup_weights();
    const int parts = for_each_part(x.rows(), [&](Work& w, Eigen::Index n0, int m) {
      if (shifted_) backward_shifted(w, x, dy, dx, n0, m);
      else backward_im2col(w, x, dy, dx, n0, m);
    }, /*zero_grads=*/true);
    RowMap<T> gw(g_, o_, in_.c * k_ * k_);
    VecMap<T> gb(g_ + wsize(), o_);
    for (int t = 0; t < parts; ++t) {
      const Work& w = work_[t];
      if (shifted_) for_each_weight([&](std::size_t i, Eigen::Index r, int c) { g_[i] += w.gw(r, c); });
      else gw += w.gw;
      gb += w.gb;
    }
  }

 private:
  struct Work {  // one thread's buffers, sized on first use
    Mat<T> col, out, dcol;  // im2col path: patches, the chunk's output or dy, patches' gradient
    Mat<T> xs, dxs;         // shifted path: space-to-depth input and its gradient
    Mat<T> gw;              // this part's weight gradient, in its path's layout
    Eigen::Matrix<T, Eigen::Dynamic, 1> gb;
  };
  std::size_t wsize() const { return static_cast<std::size_t>(o_) * in_.c * k_ * k_; }

  // Calls f(work, first sample, chunk size) for every chunk of a batch of n samples, split in one
  // contiguous part per thread. Returns the number of parts.
  template <class F>
  int for_each_part(Eigen::Index n, F&& f, bool zero_grads = false) {
    if (n <= 0) return 0;
    const int parts = omp_in_parallel() ? 1 : static_cast<int>(std::clamp<Eigen::Index>(omp_get_max_threads(), 1, n));
    if (static_cast<int>(work_.size()) < parts) work_.resize(parts);
    auto run_part = [&](int t) {
      Work& w = work_[t];
      if (zero_grads) {
        w.gw.setZero(shifted_ ? wq_.rows() : o_, shifted_ ? wq_.cols() : in_.c * k_ * k_);
        w.gb.setZero(o_);
      }
      const Eigen::Index begin = n * t / parts, end = n * (t + 1) / parts;
      for (Eigen::Index n0 = begin; n0 < end; n0 += kChunk)
        f(w, n0, static_cast<int>(std::min<Eigen::Index>(kChunk, end - n0)));
    };
    // One part runs outside any OpenMP construct: a region nested in even a one-thread team makes
    // libgomp start fresh threads for Eigen's GEMMs on every call (batch 1 went 0.5 -> 9 ms).
    if (parts == 1) {
      run_part(0);
      return 1;
    }
#pragma omp parallel for num_threads(parts) schedule(static, 1)
    for (int t = 0; t < parts; ++t) run_part(t);
    return parts;
  }

  // --- im2col ---
  void prepare_im2col(Work& w, int m, bool with_dcol) const {
    const Eigen::Index cols = static_cast<Eigen::Index>(m) * ho_ * wo_;
    w.col.resize(static_cast<Eigen::Index>(in_.c) * k_ * k_, cols);  // no-op once sized
    w.out.resize(o_, cols);
    if (with_dcol) w.dcol.resize(w.col.rows(), cols);
  }
  void forward_im2col(Work& w, const Mat<T>& x, Mat<T>& y, Eigen::Index n0, int m) const {
    const RowMap<T> wt(p_, o_, in_.c * k_ * k_);
    const VecMap<T> b(p_ + wsize(), o_);
    const Eigen::Index hw = static_cast<Eigen::Index>(ho_) * wo_;
    prepare_im2col(w, m, false);
    for (int j = 0; j < m; ++j) im2col(w.col, x.row(n0 + j).data(), j);
    w.out.noalias() = wt * w.col;
    for (int j = 0; j < m; ++j) {
      RowMap<T> yo(y.row(n0 + j).data(), o_, hw);
      yo = w.out.middleCols(j * hw, hw);
      yo.colwise() += b;
    }
  }
  void backward_im2col(Work& w, const Mat<T>& x, const Mat<T>& dy, Mat<T>* dx, Eigen::Index n0, int m) const {
    const RowMap<T> wt(p_, o_, in_.c * k_ * k_);
    const Eigen::Index hw = static_cast<Eigen::Index>(ho_) * wo_;
    prepare_im2col(w, m, dx != nullptr);
    for (int j = 0; j < m; ++j) {
      im2col(w.col, x.row(n0 + j).data(), j);  // recomputed rather than kept: cheap next to the GEMMs
      w.out.middleCols(j * hw, hw) = Eigen::Map<const Mat<T>>(dy.row(n0 + j).data(), o_, hw);
    }
    w.gw.noalias() += w.out * w.col.transpose();
    w.gb += w.out.rowwise().sum();
    if (dx) {
      w.dcol.noalias() = wt.transpose() * w.out;
      for (int j = 0; j < m; ++j) col2im(w.dcol, dx->row(n0 + j).data(), j);
    }
  }
  // Sample j of the chunk goes to columns [j*HoWo, (j+1)*HoWo) of col.
  void im2col(Mat<T>& col, const T* img, int j) const {
    const std::size_t off = static_cast<std::size_t>(j) * ho_ * wo_;
    for (int c = 0; c < in_.c; ++c)
      for (int ky = 0; ky < k_; ++ky)
        for (int kx = 0; kx < k_; ++kx) {
          T* dst = col.row((c * k_ + ky) * k_ + kx).data() + off;
          for (int oy = 0; oy < ho_; ++oy) {
            const T* src = img + (static_cast<std::size_t>(c) * in_.h + oy * s_ + ky) * in_.w + kx;
            for (int ox = 0; ox < wo_; ++ox) dst[oy * wo_ + ox] = src[ox * s_];
          }
        }
  }
  void col2im(const Mat<T>& dcol, T* img, int j) const {
    const std::size_t off = static_cast<std::size_t>(j) * ho_ * wo_;
    std::fill(img, img + in_.size(), T(0));
    for (int c = 0; c < in_.c; ++c)
      for (int ky = 0; ky < k_; ++ky)
        for (int kx = 0; kx < k_; ++kx) {
          const T* src = dcol.row((c * k_ + ky) * k_ + kx).data() + off;
          for (int oy = 0; oy < ho_; ++oy) {
            T* dst = img + (static_cast<std::size_t>(c) * in_.h + oy * s_ + ky) * in_.w + kx;
            for (int ox = 0; ox < wo_; ++ox) dst[ox * s_] += src[oy * wo_ + ox];
          }
        }
  }

  // --- shifted ---
  Eigen::Index grid() const { return static_cast<Eigen::Index>(hp_) * wp_; }
  Eigen::Index shift(int ab) const { return static_cast<Eigen::Index>(ab / q_) * wp_ + ab % q_; }
  int depth_channel(int c, int dy, int dx) const { return (c * s_ + dy) * s_ + dx; }
  void prepare_shifted(Work& w, int m) const {
    const Eigen::Index cols = (m - 1) * grid() + static_cast<Eigen::Index>(ho_) * wp_;
    // q-1 columns past the last sample: the shifted reads of its discarded columns reach them.
    w.xs.resize(static_cast<Eigen::Index>(in_.c) * s_ * s_, m * grid() + q_ - 1);
    w.xs.rightCols(q_ - 1).setZero();
    w.out.resize(o_, cols);
  }
  // Weight (o, c, a*s+dy, b*s+dx) <-> wq_ block ab = a*q+b, row o, column depth_channel(c, dy, dx).
  template <class F>
  void for_each_weight(F&& f) const {
    for (int oo = 0; oo < o_; ++oo)
      for (int c = 0; c < in_.c; ++c)
        for (int ky = 0; ky < k_; ++ky)
          for (int kx = 0; kx < k_; ++kx) {
            const int ab = (ky / s_) * q_ + kx / s_;
            f((static_cast<std::size_t>(oo * in_.c + c) * k_ + ky) * k_ + kx, ab * o_ + oo,
              depth_channel(c, ky % s_, kx % s_));
          }
  }
  void regroup_weights() {
    wq_.resize(static_cast<Eigen::Index>(q_) * q_ * o_, static_cast<Eigen::Index>(in_.c) * s_ * s_);
    for_each_weight([&](std::size_t i, Eigen::Index r, int c) { wq_(r, c) = p_[i]; });
  }
  // Row by row: one input row holds, for its dy, the wp blocks' dx = 0..s-1 interleaved. With the
  // stride known at compile time (2 and 4 in the Nature CNN) the compiler vectorises the strided
  // accesses; the runtime-stride loop was ~6% of a training run.
  template <int S>
  static void deinterleave(const T* src, T* const* dst, int n, int s) {
    const int st = S > 0 ? S : s;
    for (int dx = 0; dx < st; ++dx)
      for (int bx = 0; bx < n; ++bx) dst[dx][bx] = src[bx * st + dx];
  }
  template <int S>
  static void interleave(const T* const* src, T* dst, int n, int s) {
    const int st = S > 0 ? S : s;
    for (int dx = 0; dx < st; ++dx)
      for (int bx = 0; bx < n; ++bx) dst[bx * st + dx] = src[dx][bx];
  }
  // Calls f(row of the image, one row pointer per dx into buf, which is xs or dxs) for sample j.
  template <class Img, class F>
  void for_each_row(Img* img, Mat<T>& buf, int j, F&& f) const {
    const Eigen::Index base = j * grid();
    std::array<T*, 16> rows{};
    for (int c = 0; c < in_.c; ++c)
      for (int by = 0; by < hp_; ++by)
        for (int dy = 0; dy < s_; ++dy) {
          for (int dx = 0; dx < s_; ++dx)
            rows[dx] = buf.row(depth_channel(c, dy, dx)).data() + base + static_cast<Eigen::Index>(by) * wp_;
          f(img + (static_cast<std::size_t>(c) * in_.h + by * s_ + dy) * in_.w, rows.data());
        }
  }
  void space_to_depth(Mat<T>& xs, const T* img, int j) const {
    for_each_row(img, xs, j, [&](const T* src, T* const* dst) {
      if (s_ == 4) deinterleave<4>(src, dst, wp_, s_);
      else if (s_ == 2) deinterleave<2>(src, dst, wp_, s_);
      else deinterleave<0>(src, dst, wp_, s_);
    });
  }
  void depth_to_space(Mat<T>& dxs, T* img, int j) const {
    std::fill(img, img + in_.size(), T(0));  // pixels past the block grid get no gradient
    for_each_row(img, dxs, j, [&](T* dst, T* const* src) {
      if (s_ == 4) interleave<4>(src, dst, wp_, s_);
      else if (s_ == 2) interleave<2>(src, dst, wp_, s_);
      else interleave<0>(src, dst, wp_, s_);
    });
  }
  void forward_shifted(Work& w, const Mat<T>& x, Mat<T>& y, Eigen::Index n0, int m) const {
    const VecMap<T> b(p_ + wsize(), o_);
    prepare_shifted(w, m);
    for (int j = 0; j < m; ++j) space_to_depth(w.xs, x.row(n0 + j).data(), j);
    const Eigen::Index cols = w.out.cols();
    w.out.noalias() = wq_.topRows(o_) * w.xs.leftCols(cols);
    for (int ab = 1; ab < q_ * q_; ++ab) w.out.noalias() += wq_.middleRows(ab * o_, o_) * w.xs.middleCols(shift(ab), cols);
    for (int j = 0; j < m; ++j)
      for (int oo = 0; oo < o_; ++oo) {
        T* dst = y.row(n0 + j).data() + static_cast<std::size_t>(oo) * ho_ * wo_;
        for (int oy = 0; oy < ho_; ++oy) {
          const T* src = w.out.row(oo).data() + j * grid() + static_cast<Eigen::Index>(oy) * wp_;
          for (int ox = 0; ox < wo_; ++ox) dst[oy * wo_ + ox] = src[ox] + b[oo];
        }
      }
  }
  void backward_shifted(Work& w, const Mat<T>& x, const Mat<T>& dy, Mat<T>* dx, Eigen::Index n0, int m) const {
    prepare_shifted(w, m);
    const Eigen::Index cols = w.out.cols();
    for (int j = 0; j < m; ++j) {
      space_to_depth(w.xs, x.row(n0 + j).data(), j);
      for (int oo = 0; oo < o_; ++oo) {
        const T* src = dy.row(n0 + j).data() + static_cast<std::size_t>(oo) * ho_ * wo_;
        T* dst = w.out.row(oo).data() + j * grid();
        const Eigen::Index len = std::min<Eigen::Index>(grid(), cols - j * grid());
        std::fill(dst, dst + len, T(0));
        for (int oy = 0; oy < ho_; ++oy) std::copy(src + oy * wo_, src + (oy + 1) * wo_, dst + oy * wp_);
      }
    }
    for (int ab = 0; ab < q_ * q_; ++ab)
      w.gw.middleRows(ab * o_, o_).noalias() += w.out * w.xs.middleCols(shift(ab), cols).transpose();
    w.gb += w.out.rowwise().sum();
    if (dx) {
      w.dxs.setZero(w.xs.rows(), w.xs.cols());
      for (int ab = 0; ab < q_ * q_; ++ab)
        w.dxs.middleCols(shift(ab), cols).noalias() += wq_.middleRows(ab * o_, o_).transpose() * w.out;
      for (int j = 0; j < m; ++j) depth_to_space(w.dxs, dx->row(n0 + j).data(), j);
    }
  }

  Shape in_;
  int o_, k_, s_, ho_, wo_;
  int q_, hp_, wp_;  // shifted path: kernel in blocks, block grid
  bool shifted_ = false;
  T* p_ = nullptr;
  T* g_ = nullptr;
  Mat<T> wq_;               // shifted path: the weights regrouped, one (O, C*s*s) block per kernel offset
  std::unique_ptr<OneDnnConv> dnn_;  // the oneDNN path (float): forward, and backward where dnn_backward_
  bool dnn_backward_ = false;
  bool out_blocked_ = false;
  Mat<T> dy_chw_;  // dy reordered to CHW for the own backward of a blocked output
  std::vector<Work> work_;  // one per thread
};

template <class T>
class Activation final : public Layer<T> {
 public:
  Activation(Shape in, std::string kind) : in_(in), kind_(std::move(kind)) {
    if (kind_ != "relu" && kind_ != "tanh" && kind_ != "elu" && kind_ != "gelu")
      throw std::invalid_argument("unknown activation '" + kind_ + "'; use relu, tanh, elu or gelu");
  }
  std::string name() const override { return kind_; }
  Shape output_shape() const override { return in_; }
  bool has_kinks() const override { return kind_ == "relu"; }
  bool elementwise() const override { return true; }
  void forward(const Mat<T>& x, Mat<T>& y) override {
    if (kind_ == "relu") y = x.cwiseMax(T(0));
    else if (kind_ == "tanh") y = x.array().tanh().matrix();
    else if (kind_ == "elu") y = x.unaryExpr([](T v) { return v > 0 ? v : std::expm1(v); });
    else y = x.unaryExpr([](T v) { return gelu(v); });
  }
  void backward(const Mat<T>& x, const Mat<T>& y, const Mat<T>& dy, Mat<T>* dx) override {
    if (!dx) return;
    if (kind_ == "relu") *dx = (x.array() > T(0)).select(dy, T(0));
    else if (kind_ == "tanh") *dx = (dy.array() * (T(1) - y.array().square())).matrix();
    else if (kind_ == "elu") *dx = (x.array() > T(0)).select(dy, (dy.array() * (y.array() + T(1))).matrix());
    else *dx = (dy.array() * x.unaryExpr([](T v) { return gelu_grad(v); }).array()).matrix();
  }

 private:
  static T gelu(T v) {
    const T c = T(0.7978845608028654), u = c * (v + T(0.044715) * v * v * v);
    return T(0.5) * v * (T(1) + std::tanh(u));
  }
  static T gelu_grad(T v) {
    const T c = T(0.7978845608028654), u = c * (v + T(0.044715) * v * v * v);
    const T t = std::tanh(u);
    return T(0.5) * (T(1) + t) + T(0.5) * v * (T(1) - t * t) * c * (T(1) + T(3 * 0.044715) * v * v);
  }
  Shape in_;
  std::string kind_;
};

}  // namespace

template <class T>
std::unique_ptr<Layer<T>> make_linear(Shape in, int out) {
  return std::make_unique<Linear<T>>(in, out);
}
template <class T>
std::unique_ptr<Layer<T>> make_conv2d(Shape in, int out_channels, int kernel, int stride, ConvAlgorithm algo) {
  return std::make_unique<Conv2d<T>>(in, out_channels, kernel, stride, algo);
}
template <class T>
std::unique_ptr<Layer<T>> make_activation(Shape in, const std::string& kind) {
  return std::make_unique<Activation<T>>(in, kind);
}

template std::unique_ptr<Layer<float>> make_linear<float>(Shape, int);
template std::unique_ptr<Layer<double>> make_linear<double>(Shape, int);
template std::unique_ptr<Layer<float>> make_conv2d<float>(Shape, int, int, int, ConvAlgorithm);
template std::unique_ptr<Layer<double>> make_conv2d<double>(Shape, int, int, int, ConvAlgorithm);
template std::unique_ptr<Layer<float>> make_activation<float>(Shape, const std::string&);
template std::unique_ptr<Layer<double>> make_activation<double>(Shape, const std::string&);

}  // namespace kerb::nn
