#include "ppo/nn/conv_onednn.h"

#include <stdexcept>

#ifdef KERB_HAVE_ONEDNN

#include <algorithm>
#include <optional>
#include <type_traits>
#include <vector>

#include <oneapi/dnnl/dnnl.hpp>
#include <omp.h>

namespace kerb::nn {

bool onednn_available() { return true; }

bool onednn_space_to_depth_backward(Shape in, int k, int s) {
  return in.c < 16 && s > 1 && k % s == 0 && 16 % s == 0 && (in.c * s * s) % 16 == 0;
}

namespace {

using dnnl::memory;
using tag = memory::format_tag;

dnnl::engine& cpu_engine() {
  static dnnl::engine e(dnnl::engine::kind::cpu, 0);
  return e;
}

// A tensor in Kerb's layout (wrapping the caller's pointer) and, where the primitive wants another
// layout, its own copy in that one with the reorders between them.
struct Staged {
  memory user, inner;
  std::optional<dnnl::reorder> to_inner, to_user;
  Staged(const memory::desc& user_md, const memory::desc& inner_md, bool in, bool out) {
    user = memory(user_md, cpu_engine(), DNNL_MEMORY_NONE);
    if (inner_md == user_md) return;
    inner = memory(inner_md, cpu_engine());
    if (in) to_inner.emplace(user, inner);
    if (out) to_user.emplace(inner, user);
  }
  const memory& compute() const { return inner ? inner : user; }
  void bind(const void* p) { user.set_data_handle(const_cast<void*>(p)); }
  void in(dnnl::stream& s) {
    if (to_inner) to_inner->execute(s, user, inner);
  }
  void out(dnnl::stream& s) {
    if (to_user) to_user->execute(s, inner, user);
  }
};

// The space-to-depth form of a convolution's input: channel c*s*s + dy*s + dx of block (by, bx)
// holds pixel (by*s + dy, bx*s + dx) of channel c; hp x wp blocks, the rows and columns past them
// cropped (no output reads them). Stored in nChw16c, where a run of s pixels of one input row is s
// consecutive floats of one block (16 % s == 0).
struct SpaceToDepth {
  Shape in;
  int s, hp, wp;
  std::size_t size() const { return static_cast<std::size_t>(in.c) * s * s * hp * wp; }

  // Calls f(index of an input row, where its first run of s pixels goes in the packed tensor) for
  // rows y < hp*s of every channel of every sample.
  template <class F>
  void for_each_row(int n, F&& f) const {
    const int blocks = in.c * s * s / 16;
    const std::size_t plane = static_cast<std::size_t>(hp) * wp * 16;
    for (int j = 0; j < n; ++j)
      for (int c = 0; c < in.c; ++c)
        for (int y = 0; y < hp * s; ++y) {
          const int ch = c * s * s + (y % s) * s;
          const std::size_t pixel_row = (static_cast<std::size_t>(j) * in.c + c) * in.h + y;
          f(pixel_row, (static_cast<std::size_t>(j) * blocks + ch / 16) * plane + static_cast<std::size_t>(y / s) * wp * 16 + ch % 16);
        }
  }
  void pack(const float* x, int n, float* xs) const {
    with_stride([&](auto S) {
      for_each_row(n, [&](std::size_t row, std::size_t at) {
        const float* src = x + row * in.w;
        for (int bx = 0; bx < wp; ++bx) std::copy_n(src + bx * S(), S(), xs + at + bx * 16);
      });
    });
  }
  // The inverse, zero where the crop dropped pixels.
  void unpack(const float* xs, int n, float* x) const {
    std::fill(x, x + static_cast<std::size_t>(n) * in.size(), 0.f);
    with_stride([&](auto S) {
      for_each_row(n, [&](std::size_t row, std::size_t at) {
        float* dst = x + row * in.w;
        for (int bx = 0; bx < wp; ++bx) std::copy_n(xs + at + bx * 16, S(), dst + bx * S());
      });
    });
  }
  // The stride as a compile-time constant (a divisor of 16 above 1): runs of s floats are then
  // copied inline instead of by one memmove call each (conv1's backward at batch 128: 12.1 ms
  // against 15.6 with the calls).
  template <class F>
  void with_stride(F&& f) const {
    switch (s) {
      case 2: return f(std::integral_constant<int, 2>{});
      case 4: return f(std::integral_constant<int, 4>{});
      case 8: return f(std::integral_constant<int, 8>{});
      default: return f(std::integral_constant<int, 16>{});
    }
  }
  // Weights (O, C, k, k) <-> the stride-1 convolution's (O, C*s*s, q, q).
  template <class F>
  void for_each_weight(int o, int k, F&& f) const {
    const int q = k / s;
    for (int i = 0; i < o; ++i)
      for (int c = 0; c < in.c; ++c)
        for (int ky = 0; ky < k; ++ky)
          for (int kx = 0; kx < k; ++kx) {
            const int ch = c * s * s + (ky % s) * s + kx % s;
            f(((static_cast<std::size_t>(i) * in.c + c) * k + ky) * k + kx,
              ((static_cast<std::size_t>(i) * in.c * s * s + ch) * q + ky / s) * q + kx / s);
          }
  }
};

}  // namespace

// The primitives and buffers for one batch size and thread count.
struct Prims {
  int n, threads;
  dnnl::convolution_forward fwd;
  dnnl::convolution_backward_data bwd_data;
  dnnl::convolution_backward_weights bwd_w;
  Staged f_src, f_w, f_dst;              // forward
  Staged d_ddst, d_w, d_dsrc;            // backward data
  Staged w_src, w_ddst, w_dw;            // backward weights
  memory w_db, scratch;
  std::vector<float> dw, db;             // this call's weight and bias gradients, before adding
  memory blocked_out{}, chw_out{};       // output_to_chw, made on its first call
  std::optional<dnnl::reorder> to_chw{};
};

struct OneDnnConv::Impl {
  Shape in;
  int o, k, s, ho, wo;
  bool src_blocked = false, dst_blocked = false;
  dnnl::stream stream{cpu_engine()};
  std::vector<std::unique_ptr<Prims>> cache;
  // Backward through the space-to-depth form (onednn_space_to_depth_backward): the stride-1
  // convolution, its weights and weight gradient, the packed input and its gradient.
  std::optional<SpaceToDepth> s2d;
  std::unique_ptr<OneDnnConv> s2d_conv;
  std::vector<float> s2d_w, s2d_gw, s2d_x, s2d_dx;

  void backward_s2d(const float* x, const float* dy, int n, const float* w, float* gw, float* gb, float* dx) {
    const SpaceToDepth& t = *s2d;
    s2d_x.resize(static_cast<std::size_t>(n) * t.size());  // no-op once sized for the largest batch
    t.pack(x, n, s2d_x.data());
    if (dx) {
      s2d_dx.resize(s2d_x.size());
      t.for_each_weight(o, k, [&](std::size_t i, std::size_t j) { s2d_w[j] = w[i]; });
    }
    std::fill(s2d_gw.begin(), s2d_gw.end(), 0.f);
    s2d_conv->backward(s2d_x.data(), dy, n, s2d_w.data(), s2d_gw.data(), gb, dx ? s2d_dx.data() : nullptr);
    t.for_each_weight(o, k, [&](std::size_t i, std::size_t j) { gw[i] += s2d_gw[j]; });
    if (dx) t.unpack(s2d_dx.data(), n, dx);
  }

  // oneDNN splits its work over omp_get_max_threads() threads, fixed when a primitive is made, and
  // some kernels wait at a barrier for all of them; inside a parallel region a nested one gets a
  // single thread, so such a kernel would wait forever. There the caller's thread limits oneDNN to
  // itself (an ICV of this region's task only).
  Prims& prims(int n) {
    if (omp_in_parallel()) omp_set_num_threads(1);
    const int threads = omp_get_max_threads();
    for (auto& p : cache)
      if (p->n == n && p->threads == threads) return *p;
    const memory::dims src_d{n, in.c, in.h, in.w}, w_d{o, in.c, k, k}, b_d{o}, dst_d{n, o, ho, wo};
    const memory::dims strides{s, s}, pad{0, 0};
    const auto f32 = memory::data_type::f32;
    const memory::desc src_user(src_d, f32, src_blocked ? tag::nChw16c : tag::nchw),
        dst_user(dst_d, f32, dst_blocked ? tag::nChw16c : tag::nchw), w_user(w_d, f32, tag::oihw), b_md(b_d, f32, tag::x);
    const memory::desc src_any(src_d, f32, tag::any), dst_any(dst_d, f32, tag::any), w_any(w_d, f32, tag::any);
    dnnl::primitive_attr attr;
    attr.set_scratchpad_mode(dnnl::scratchpad_mode::user);
    const auto algo = dnnl::algorithm::convolution_direct;
    const dnnl::convolution_forward::primitive_desc fpd(
        {dnnl::prop_kind::forward_training, algo, src_any, w_any, b_md, dst_any, strides, pad, pad}, attr, cpu_engine());
    const dnnl::convolution_backward_data::primitive_desc bdpd({algo, src_any, w_any, dst_any, strides, pad, pad}, attr,
                                                               cpu_engine(), fpd);
    const dnnl::convolution_backward_weights::primitive_desc bwpd({algo, src_any, w_any, b_md, dst_any, strides, pad, pad},
                                                                  attr, cpu_engine(), fpd);
    std::size_t scratch = std::max({fpd.scratchpad_desc().get_size(), bdpd.scratchpad_desc().get_size(),
                                    bwpd.scratchpad_desc().get_size()});
    auto p = std::unique_ptr<Prims>(new Prims{
        n, threads, dnnl::convolution_forward(fpd), dnnl::convolution_backward_data(bdpd), dnnl::convolution_backward_weights(bwpd),
        Staged(src_user, fpd.src_desc(), true, false), Staged(w_user, fpd.weights_desc(), true, false),
        Staged(dst_user, fpd.dst_desc(), false, true), Staged(dst_user, bdpd.diff_dst_desc(), true, false),
        Staged(w_user, bdpd.weights_desc(), true, false), Staged(src_user, bdpd.diff_src_desc(), false, true),
        Staged(src_user, bwpd.src_desc(), true, false), Staged(dst_user, bwpd.diff_dst_desc(), true, false),
        Staged(w_user, bwpd.diff_weights_desc(), false, true), memory(b_md, cpu_engine(), DNNL_MEMORY_NONE),
        memory(memory::desc({static_cast<memory::dim>(scratch)}, memory::data_type::u8, tag::x), cpu_engine()),
        std::vector<float>(static_cast<std::size_t>(o) * in.c * k * k), std::vector<float>(o)});
    cache.push_back(std::move(p));
    return *cache.back();
  }
};

OneDnnConv::OneDnnConv(Shape in, int out, int k, int s, bool src_blocked, bool dst_blocked)
    : impl_(std::make_unique<Impl>()) {
  if ((src_blocked && in.c % 16 != 0) || (dst_blocked && out % 16 != 0))
    throw std::invalid_argument("conv2d: the blocked layout needs a multiple of 16 channels");
  impl_->in = in, impl_->o = out, impl_->k = k, impl_->s = s;
  impl_->src_blocked = src_blocked, impl_->dst_blocked = dst_blocked;
  impl_->ho = (in.h - k) / s + 1;
  impl_->wo = (in.w - k) / s + 1;
  if (impl_->ho <= 0 || impl_->wo <= 0) throw std::invalid_argument("conv2d: kernel larger than its input");
  if (onednn_space_to_depth_backward(in, k, s)) {
    const int q = k / s;
    const SpaceToDepth t{in, s, impl_->ho + q - 1, impl_->wo + q - 1};
    impl_->s2d = t;
    impl_->s2d_conv = std::make_unique<OneDnnConv>(Shape{in.c * s * s, t.hp, t.wp}, out, q, 1, true, dst_blocked);
    impl_->s2d_w.assign(static_cast<std::size_t>(out) * in.c * k * k, 0.f);
    impl_->s2d_gw.assign(impl_->s2d_w.size(), 0.f);
  }
}

OneDnnConv::~OneDnnConv() = default;

void OneDnnConv::forward(const float* x, int n, const float* w, const float* b, float* y) {
  Prims& p = impl_->prims(n);
  dnnl::stream& st = impl_->stream;
  p.f_src.bind(x), p.f_w.bind(w), p.f_dst.bind(y);
  p.w_db.set_data_handle(const_cast<float*>(b));
  p.f_src.in(st), p.f_w.in(st);
  p.fwd.execute(st, {{DNNL_ARG_SRC, p.f_src.compute()},
                     {DNNL_ARG_WEIGHTS, p.f_w.compute()},
                     {DNNL_ARG_BIAS, p.w_db},
                     {DNNL_ARG_DST, p.f_dst.compute()},
                     {DNNL_ARG_SCRATCHPAD, p.scratch}});
  p.f_dst.out(st);
  st.wait();
}

void OneDnnConv::backward(const float* x, const float* dy, int n, const float* w, float* gw, float* gb, float* dx) {
  if (impl_->s2d) return impl_->backward_s2d(x, dy, n, w, gw, gb, dx);
  Prims& p = impl_->prims(n);
  dnnl::stream& st = impl_->stream;
  p.w_src.bind(x), p.w_ddst.bind(dy), p.w_dw.bind(p.dw.data());
  p.w_db.set_data_handle(p.db.data());
  p.w_src.in(st), p.w_ddst.in(st);
  p.bwd_w.execute(st, {{DNNL_ARG_SRC, p.w_src.compute()},
                       {DNNL_ARG_DIFF_DST, p.w_ddst.compute()},
                       {DNNL_ARG_DIFF_WEIGHTS, p.w_dw.compute()},
                       {DNNL_ARG_DIFF_BIAS, p.w_db},
                       {DNNL_ARG_SCRATCHPAD, p.scratch}});
  p.w_dw.out(st);
  if (dx) {
    p.d_ddst.bind(dy), p.d_w.bind(w), p.d_dsrc.bind(dx);
    p.d_ddst.in(st), p.d_w.in(st);
    p.bwd_data.execute(st, {{DNNL_ARG_DIFF_DST, p.d_ddst.compute()},
                            {DNNL_ARG_WEIGHTS, p.d_w.compute()},
                            {DNNL_ARG_DIFF_SRC, p.d_dsrc.compute()},
                            {DNNL_ARG_SCRATCHPAD, p.scratch}});
    p.d_dsrc.out(st);
  }
  st.wait();
  for (std::size_t i = 0; i < p.dw.size(); ++i) gw[i] += p.dw[i];
  for (std::size_t i = 0; i < p.db.size(); ++i) gb[i] += p.db[i];
}

void OneDnnConv::output_to_chw(const float* y, int n, float* chw) {
  const Impl& m = *impl_;
  const std::size_t size = static_cast<std::size_t>(n) * m.o * m.ho * m.wo;
  if (!m.dst_blocked) {
    std::copy(y, y + size, chw);
    return;
  }
  Prims& p = impl_->prims(n);
  const memory::dims d{n, m.o, m.ho, m.wo};
  if (!p.to_chw) {
    p.blocked_out = memory(memory::desc(d, memory::data_type::f32, tag::nChw16c), cpu_engine(), DNNL_MEMORY_NONE);
    p.chw_out = memory(memory::desc(d, memory::data_type::f32, tag::nchw), cpu_engine(), DNNL_MEMORY_NONE);
    p.to_chw.emplace(p.blocked_out, p.chw_out);
  }
  p.blocked_out.set_data_handle(const_cast<float*>(y));
  p.chw_out.set_data_handle(chw);
  p.to_chw->execute(impl_->stream, p.blocked_out, p.chw_out);
  impl_->stream.wait();
}

}  // namespace kerb::nn

#else  // no oneDNN in this build

namespace kerb::nn {

bool onednn_available() { return false; }
bool onednn_space_to_depth_backward(Shape, int, int) { return false; }

struct OneDnnConv::Impl {};

OneDnnConv::OneDnnConv(Shape, int, int, int, bool, bool) {
  throw std::runtime_error("conv2d: this build has no oneDNN (install libdnnl-dev and configure with -DKERB_ONEDNN=ON)");
}
OneDnnConv::~OneDnnConv() = default;
void OneDnnConv::forward(const float*, int, const float*, const float*, float*) {}
void OneDnnConv::backward(const float*, const float*, int, const float*, float*, float*, float*) {}
void OneDnnConv::output_to_chw(const float*, int, float*) {}

}  // namespace kerb::nn

#endif
