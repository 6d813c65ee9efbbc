#include "ppo/nn/layers.h"

#include <array>
#include <cmath>
#include <stdexcept>

#include <Eigen/QR>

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
class Linear final : public Layer<T> {
 public:
  Linear(Shape in, int out) : in_(in.size()), out_(out) {}
  std::string name() const override { return "linear(" + std::to_string(in_) + "->" + std::to_string(out_) + ")"; }
  Shape output_shape() const override { return {out_, 1, 1}; }
  std::size_t num_params() const override { return static_cast<std::size_t>(out_) * in_ + out_; }
  void bind(T* p, T* g) override { p_ = p, g_ = g; }
  void init(InitKind kind, double gain, std::mt19937_64& rng) override {
    if (kind == InitKind::kOrthogonal) {
      orthogonal(p_, out_, in_, gain, rng);
      for (int i = 0; i < out_; ++i) p_[static_cast<std::size_t>(out_) * in_ + i] = 0;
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

// Convolution without padding, by im2col: samples are processed in chunks so each chunk is one
// large GEMM, out(O, chunk*HoWo) = W(O, CKK) col(CKK, chunk*HoWo), which runs near GEMM speed where
// one GEMM per sample (HoWo = 49..400 columns) would not.
template <class T>
class Conv2d final : public Layer<T> {
 public:
  static constexpr int kChunk = 16;
  static constexpr double kMaxShiftWaste = 0.25;
  Conv2d(Shape in, int out, int k, int s, ConvAlgorithm algo) : in_(in), o_(out), k_(k), s_(s) {
    ho_ = (in.h - k) / s + 1;
    wo_ = (in.w - k) / s + 1;
    if (ho_ <= 0 || wo_ <= 0) throw std::invalid_argument("conv2d: kernel larger than its input");
    q_ = k_ / s_;
    hp_ = ho_ + q_ - 1;
    wp_ = wo_ + q_ - 1;
    const bool can_shift = k_ % s_ == 0 && s_ <= 16;
    if (algo == ConvAlgorithm::kShifted && !can_shift)
      throw std::invalid_argument("conv2d: the shifted algorithm needs a stride (at most 16) that divides the kernel");
    // Auto: shifted where it wastes little. Its GEMMs also compute the q-1 block columns and rows
    // past the output's edge, then discard them. Measured with `nn-bench --layers` (both ways in one
    // process): 9% waste (8x8/4 on 84x84) and 19% (4x4/2 on 20x20) are 20-30% faster than im2col;
    // 40% (3x3/1 on 9x9) is slower.
    const double waste = 1.0 - static_cast<double>(ho_) * wo_ / (static_cast<double>(hp_) * wp_);
    shifted_ = algo == ConvAlgorithm::kShifted || (algo == ConvAlgorithm::kAuto && can_shift && waste <= kMaxShiftWaste);
  }
  std::string name() const override {
    return "conv2d(" + std::to_string(in_.c) + "->" + std::to_string(o_) + ", " + std::to_string(k_) + "x" +
           std::to_string(k_) + "/" + std::to_string(s_) + ")";
  }
  Shape output_shape() const override { return {o_, ho_, wo_}; }
  std::size_t num_params() const override { return wsize() + o_; }
  void bind(T* p, T* g) override { p_ = p, g_ = g; }
  void init(InitKind kind, double gain, std::mt19937_64& rng) override {
    const int fan_in = in_.c * k_ * k_;
    if (kind == InitKind::kOrthogonal) {
      orthogonal(p_, o_, fan_in, gain, rng);
      for (int i = 0; i < o_; ++i) p_[wsize() + i] = 0;
    } else {
      torch_default(p_, wsize(), p_ + wsize(), o_, fan_in, rng);
    }
  }
  void forward(const Mat<T>& x, Mat<T>& y) override {
    if (shifted_) return forward_shifted(x, y);
    const RowMap<T> w(p_, o_, in_.c * k_ * k_);
    const VecMap<T> b(p_ + wsize(), o_);
    const Eigen::Index hw = static_cast<Eigen::Index>(ho_) * wo_;
    for (Eigen::Index n0 = 0; n0 < x.rows(); n0 += kChunk) {
      const int m = static_cast<int>(std::min<Eigen::Index>(kChunk, x.rows() - n0));
      prepare(m);
#pragma omp parallel for schedule(static) if (m > 1)
      for (int j = 0; j < m; ++j) im2col(x.row(n0 + j).data(), j);
      out_.noalias() = w * col_;
      for (int j = 0; j < m; ++j) {
        RowMap<T> yo(y.row(n0 + j).data(), o_, hw);
        yo = out_.middleCols(j * hw, hw);
        yo.colwise() += b;
      }
    }
  }
  void backward(const Mat<T>& x, const Mat<T>&, const Mat<T>& dy, Mat<T>* dx) override {
    if (shifted_) return backward_shifted(x, dy, dx);
    const RowMap<T> w(p_, o_, in_.c * k_ * k_);
    RowMap<T> gw(g_, o_, in_.c * k_ * k_);
    VecMap<T> gb(g_ + wsize(), o_);
    const Eigen::Index hw = static_cast<Eigen::Index>(ho_) * wo_;
    for (Eigen::Index n0 = 0; n0 < x.rows(); n0 += kChunk) {
      const int m = static_cast<int>(std::min<Eigen::Index>(kChunk, x.rows() - n0));
      prepare(m);
#pragma omp parallel for schedule(static) if (m > 1)
      for (int j = 0; j < m; ++j) {
        im2col(x.row(n0 + j).data(), j);  // recomputed rather than kept: cheap next to the GEMMs
        out_.middleCols(j * hw, hw) = Eigen::Map<const Mat<T>>(dy.row(n0 + j).data(), o_, hw);
      }
      gw.noalias() += out_ * col_.transpose();
      gb += out_.rowwise().sum();
      if (dx) {
        dcol_.noalias() = w.transpose() * out_;
#pragma omp parallel for schedule(static) if (m > 1)
        for (int j = 0; j < m; ++j) col2im(dx->row(n0 + j).data(), j);
      }
    }
  }

 private:
  std::size_t wsize() const { return static_cast<std::size_t>(o_) * in_.c * k_ * k_; }
  void prepare(int m) {
    const Eigen::Index cols = static_cast<Eigen::Index>(m) * ho_ * wo_;
    col_.resize(static_cast<Eigen::Index>(in_.c) * k_ * k_, cols);  // no-op once sized
    out_.resize(o_, cols);
    dcol_.resize(col_.rows(), cols);
  }
  // Sample j of the chunk goes to columns [j*HoWo, (j+1)*HoWo) of col_.
  void im2col(const T* img, int j) {
    const std::size_t off = static_cast<std::size_t>(j) * ho_ * wo_;
    for (int c = 0; c < in_.c; ++c)
      for (int ky = 0; ky < k_; ++ky)
        for (int kx = 0; kx < k_; ++kx) {
          T* dst = col_.row((c * k_ + ky) * k_ + kx).data() + off;
          for (int oy = 0; oy < ho_; ++oy) {
            const T* src = img + (static_cast<std::size_t>(c) * in_.h + oy * s_ + ky) * in_.w + kx;
            for (int ox = 0; ox < wo_; ++ox) dst[oy * wo_ + ox] = src[ox * s_];
          }
        }
  }
  void col2im(T* img, int j) {
    const std::size_t off = static_cast<std::size_t>(j) * ho_ * wo_;
    std::fill(img, img + in_.size(), T(0));
    for (int c = 0; c < in_.c; ++c)
      for (int ky = 0; ky < k_; ++ky)
        for (int kx = 0; kx < k_; ++kx) {
          const T* src = dcol_.row((c * k_ + ky) * k_ + kx).data() + off;
          for (int oy = 0; oy < ho_; ++oy) {
            T* dst = img + (static_cast<std::size_t>(c) * in_.h + oy * s_ + ky) * in_.w + kx;
            for (int ox = 0; ox < wo_; ++ox) dst[ox * s_] += src[oy * wo_ + ox];
          }
        }
  }

  // The shifted path (kernel k a multiple of stride s, q = k/s). Space-to-depth by s turns the
  // k x k / s convolution into a q x q / 1 one over C*s*s channels on the hp x wp grid of s x s
  // blocks. A q x q / 1 convolution is a sum of q*q GEMMs, one per kernel offset (a, b), and when
  // the outputs are laid out on the block grid's own pitch (sample j at column j*hp*wp, output
  // (oy, ox) at oy*wp + ox), offset (a, b) is the column shift a*wp + b: every GEMM reads the
  // space-to-depth buffer in place, and no im2col matrix is built (it was ~40% of conv1's time).
  // Columns with ox >= wo or oy >= ho are computed and discarded; in backward their dy is zero.
  Eigen::Index grid() const { return static_cast<Eigen::Index>(hp_) * wp_; }
  Eigen::Index shift(int ab) const { return static_cast<Eigen::Index>(ab / q_) * wp_ + ab % q_; }
  int depth_channel(int c, int dy, int dx) const { return (c * s_ + dy) * s_ + dx; }
  void prepare_shifted(int m) {
    const Eigen::Index cols = (m - 1) * grid() + static_cast<Eigen::Index>(ho_) * wp_;
    // q-1 columns past the last sample: the shifted reads of its discarded columns reach them.
    xs_.resize(static_cast<Eigen::Index>(in_.c) * s_ * s_, m * grid() + q_ - 1);
    xs_.rightCols(q_ - 1).setZero();
    out_.resize(o_, cols);
  }
  // Weight (o, c, a*s+dy, b*s+dx) -> wq_ block ab = a*q+b, row o, column depth_channel(c, dy, dx).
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
  // Calls f(row of the image, one row pointer per dx into m, which is xs_ or dxs_) for sample j.
  template <class Img, class Buf, class F>
  void for_each_row(Img* img, Buf& m, int j, F&& f) const {
    const Eigen::Index base = j * grid();
    std::array<decltype(m.row(0).data()), 16> rows{};
    for (int c = 0; c < in_.c; ++c)
      for (int by = 0; by < hp_; ++by)
        for (int dy = 0; dy < s_; ++dy) {
          for (int dx = 0; dx < s_; ++dx)
            rows[dx] = m.row(depth_channel(c, dy, dx)).data() + base + static_cast<Eigen::Index>(by) * wp_;
          f(img + (static_cast<std::size_t>(c) * in_.h + by * s_ + dy) * in_.w, rows.data());
        }
  }
  void space_to_depth(const T* img, int j) {
    for_each_row(img, xs_, j, [&](const T* src, T* const* dst) {
      if (s_ == 4) deinterleave<4>(src, dst, wp_, s_);
      else if (s_ == 2) deinterleave<2>(src, dst, wp_, s_);
      else deinterleave<0>(src, dst, wp_, s_);
    });
  }
  void depth_to_space(T* img, int j) {
    std::fill(img, img + in_.size(), T(0));  // pixels past the block grid get no gradient
    for_each_row(img, dxs_, j, [&](T* dst, T* const* src) {
      if (s_ == 4) interleave<4>(src, dst, wp_, s_);
      else if (s_ == 2) interleave<2>(src, dst, wp_, s_);
      else interleave<0>(src, dst, wp_, s_);
    });
  }
  void forward_shifted(const Mat<T>& x, Mat<T>& y) {
    const VecMap<T> b(p_ + wsize(), o_);
    wq_.resize(static_cast<Eigen::Index>(q_) * q_ * o_, static_cast<Eigen::Index>(in_.c) * s_ * s_);
    for_each_weight([&](std::size_t w, Eigen::Index r, int c) { wq_(r, c) = p_[w]; });
    for (Eigen::Index n0 = 0; n0 < x.rows(); n0 += kChunk) {
      const int m = static_cast<int>(std::min<Eigen::Index>(kChunk, x.rows() - n0));
      prepare_shifted(m);
#pragma omp parallel for schedule(static) if (m > 1)
      for (int j = 0; j < m; ++j) space_to_depth(x.row(n0 + j).data(), j);
      const Eigen::Index cols = out_.cols();
      out_.noalias() = wq_.topRows(o_) * xs_.leftCols(cols);
      for (int ab = 1; ab < q_ * q_; ++ab) out_.noalias() += wq_.middleRows(ab * o_, o_) * xs_.middleCols(shift(ab), cols);
      for (int j = 0; j < m; ++j)
        for (int oo = 0; oo < o_; ++oo) {
          T* dst = y.row(n0 + j).data() + static_cast<std::size_t>(oo) * ho_ * wo_;
          for (int oy = 0; oy < ho_; ++oy) {
            const T* src = out_.row(oo).data() + j * grid() + static_cast<Eigen::Index>(oy) * wp_;
            for (int ox = 0; ox < wo_; ++ox) dst[oy * wo_ + ox] = src[ox] + b[oo];
          }
        }
    }
  }
  void backward_shifted(const Mat<T>& x, const Mat<T>& dy, Mat<T>* dx) {
    VecMap<T> gb(g_ + wsize(), o_);
    wq_.resize(static_cast<Eigen::Index>(q_) * q_ * o_, static_cast<Eigen::Index>(in_.c) * s_ * s_);
    for_each_weight([&](std::size_t w, Eigen::Index r, int c) { wq_(r, c) = p_[w]; });
    gq_.setZero(wq_.rows(), wq_.cols());
    for (Eigen::Index n0 = 0; n0 < x.rows(); n0 += kChunk) {
      const int m = static_cast<int>(std::min<Eigen::Index>(kChunk, x.rows() - n0));
      prepare_shifted(m);
      const Eigen::Index cols = out_.cols();
#pragma omp parallel for schedule(static) if (m > 1)
      for (int j = 0; j < m; ++j) {
        space_to_depth(x.row(n0 + j).data(), j);
        for (int oo = 0; oo < o_; ++oo) {
          const T* src = dy.row(n0 + j).data() + static_cast<std::size_t>(oo) * ho_ * wo_;
          T* dst = out_.row(oo).data() + j * grid();
          const Eigen::Index len = std::min<Eigen::Index>(grid(), cols - j * grid());
          std::fill(dst, dst + len, T(0));
          for (int oy = 0; oy < ho_; ++oy) std::copy(src + oy * wo_, src + (oy + 1) * wo_, dst + oy * wp_);
        }
      }
      for (int ab = 0; ab < q_ * q_; ++ab)
        gq_.middleRows(ab * o_, o_).noalias() += out_ * xs_.middleCols(shift(ab), cols).transpose();
      gb += out_.rowwise().sum();
      if (dx) {
        dxs_.setZero(xs_.rows(), xs_.cols());
        for (int ab = 0; ab < q_ * q_; ++ab)
          dxs_.middleCols(shift(ab), cols).noalias() += wq_.middleRows(ab * o_, o_).transpose() * out_;
#pragma omp parallel for schedule(static) if (m > 1)
        for (int j = 0; j < m; ++j) depth_to_space(dx->row(n0 + j).data(), j);
      }
    }
    for_each_weight([&](std::size_t w, Eigen::Index r, int c) { g_[w] += gq_(r, c); });
  }

  Shape in_;
  int o_, k_, s_, ho_, wo_;
  int q_, hp_, wp_;  // shifted path: kernel in blocks, block grid
  bool shifted_ = false;
  T* p_ = nullptr;
  T* g_ = nullptr;
  Mat<T> col_, out_, dcol_;
  Mat<T> xs_, dxs_, wq_, gq_;  // shifted path: space-to-depth input and its gradient, regrouped weights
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
