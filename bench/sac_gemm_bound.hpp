// The GEMM bound of one SAC update: every matrix product the update does, from the layer
// shapes, each timed alone at the whole batch's shape and the update's precision, with both
// libraries at hand: libtorch's torch::mm (OpenBLAS in fp32, oneDNN in bf16) and oneDNN's matmul
// as the update calls it (Matmul, in the update's layouts, a weight gradient in either of its
// two). Each product counts at the fastest of these, and the products are summed: no update can be
// faster than its matrix products, so `bound_ms` is what an update would take if everything else
// were free.
//   Per layer (in → out) at batch B:  forward X·Wᵀ (B × in · in × out),
//   weight gradient dYᵀ·X (out × B · B × in), input gradient dY·W (B × out · out × in).
//   One update (docs/measurements, bench/sac_step.cpp): forward π, Q1, Q2 and V on (s, a),
//   Q1 and Q2 on (s, ã), V_targ on s'; weight gradients of π, Q1, Q2, V; input gradients of
//   every layer but the first of π, Q1, Q2 and V, and of all of Q1 on (s, ã) (L_π reaches π
//   through it).
#pragma once

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "metaacl/students/sac/matmul.hpp"

namespace metaacl::bench {

struct GemmBound {
  double gflop = 0;      // the update's matrix products
  double bound_ms = 0;   // their time, each timed alone at the faster library
  double torch_ms = 0;   // all of them through torch::mm
  double onednn_ms = 0;  // all of them through oneDNN's matmul
};

// ms per call of `product`, after three calls to warm it.
template <typename Product>
double time_ms(Product product) {
  for (int i = 0; i < 3; ++i) product();
  const int reps = 20;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) product();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
             .count() /
         reps;
}

inline GemmBound sac_gemm_bound(int obs, int act, const std::vector<int>& hidden, int batch,
                                torch::ScalarType type) {
  struct Layer {
    long in, out;
  };
  auto layers = [&](int in, int out) {
    std::vector<Layer> net;
    long previous = in;
    for (int h : hidden) {
      net.push_back({previous, h});
      previous = h;
    }
    if (out > 0) net.push_back({previous, out});
    return net;
  };
  std::vector<Layer> trunk = layers(obs, 0);
  trunk.push_back({hidden.back(), act});  // μ head
  trunk.push_back({hidden.back(), act});  // log σ head
  const std::vector<Layer> pi = trunk, q = layers(obs + act, 1), v = layers(obs, 1);

  struct Product {
    long m, k, n;              // (m × k) · (k × n)
    bool transpose_a = false;  // as the update stores A: δ [rows × out] for δᵀ·x
    bool transpose_b = false;  // and B: W [out × in] for x·Wᵀ
  };
  std::vector<Product> products;
  auto forward = [&](const std::vector<Layer>& net) {
    for (const Layer& l : net) products.push_back({batch, l.in, l.out, false, true});
  };
  auto weight_gradients = [&](const std::vector<Layer>& net) {
    for (const Layer& l : net) products.push_back({l.out, batch, l.in, true, false});
  };
  auto input_gradients = [&](const std::vector<Layer>& net, bool first_too) {
    for (std::size_t i = first_too ? 0 : 1; i < net.size(); ++i)
      products.push_back({batch, net[i].out, net[i].in});
  };
  for (const auto* net : {&pi, &q, &q, &v, &q, &q, &v}) forward(*net);
  for (const auto* net : {&pi, &q, &q, &v}) weight_gradients(*net);
  // The heads of π both follow the trunk's last layer: "not the first" of π is all but layer 0.
  for (const auto* net : {&pi, &q, &q, &v}) input_gradients(*net, false);
  input_gradients(q, true);

  GemmBound bound;
  torch::NoGradGuard no_grad;
  auto onednn_time_ms = [](const Product& p, ElementType element, torch::ScalarType type) {
    const Matmul matmul({static_cast<int>(p.m), static_cast<int>(p.k), static_cast<int>(p.n),
                         p.transpose_a, p.transpose_b, element, ElementType::kF32});
    const torch::Tensor a =
        torch::randn({p.transpose_a ? p.k : p.m, p.transpose_a ? p.m : p.k}).to(type);
    const torch::Tensor b =
        torch::randn({p.transpose_b ? p.n : p.k, p.transpose_b ? p.k : p.n}).to(type);
    torch::Tensor y = torch::empty({p.m, p.n});
    return time_ms([&] { matmul.run(a.data_ptr(), b.data_ptr(), nullptr, y.data_ptr()); });
  };
  const ElementType element = type == torch::kBFloat16 ? ElementType::kBF16 : ElementType::kF32;
  for (const Product& p : products) {
    bound.gflop += 2.0 * p.m * p.k * p.n * 1e-9;
    const torch::Tensor a = torch::randn({p.m, p.k}).to(type);
    const torch::Tensor b = torch::randn({p.n, p.k}).to(type).t();  // a transposed view, as linear
    const double torch_ms = time_ms([&] { torch::mm(a, b); });
    double onednn_ms = onednn_time_ms(p, element, type);
    // A weight gradient δᵀ·x may also be computed as its transpose xᵀ·δ (as DenseNet does for
    // the first layers): the faster layout counts.
    if (p.transpose_a && !p.transpose_b) {
      onednn_ms = std::min(onednn_ms, onednn_time_ms({p.n, p.k, p.m, true, false}, element, type));
    }
    bound.torch_ms += torch_ms;
    bound.onednn_ms += onednn_ms;
    bound.bound_ms += std::min(torch_ms, onednn_ms);
  }
  return bound;
}

}  // namespace metaacl::bench
