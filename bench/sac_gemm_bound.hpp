// The GEMM bound of one SAC update: every matrix product the update does, from the layer
// shapes, each timed alone at the same shapes and precision (the same library path as the
// update: torch::mm on a transposed weight view), summed. No update can be faster than its
// matrix products, so `bound_ms` is what an update would take if everything else were free.
//   Per layer (in → out) at batch B:  forward X·Wᵀ (B × in · in × out),
//   weight gradient dYᵀ·X (out × B · B × in), input gradient dY·W (B × out · out × in).
//   One update (docs/measurements, bench/sac_step.cpp): forward π, Q1, Q2 and V on (s, a),
//   Q1 and Q2 on (s, ã), V_targ on s'; weight gradients of π, Q1, Q2, V; input gradients of
//   every layer but the first of π, Q1, Q2 and V, and of all of Q1 on (s, ã) (L_π reaches π
//   through it).
#pragma once

#include <torch/torch.h>

#include <chrono>
#include <vector>

namespace metaacl::bench {

struct GemmBound {
  double gflop = 0;     // the update's matrix products
  double bound_ms = 0;  // their time, each timed alone
};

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
    long m, k, n;  // (m × k) · (k × n)
  };
  std::vector<Product> products;
  auto forward = [&](const std::vector<Layer>& net) {
    for (const Layer& l : net) products.push_back({batch, l.in, l.out});
  };
  auto weight_gradients = [&](const std::vector<Layer>& net) {
    for (const Layer& l : net) products.push_back({l.out, batch, l.in});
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
  for (const Product& p : products) {
    bound.gflop += 2.0 * p.m * p.k * p.n * 1e-9;
    const torch::Tensor a = torch::randn({p.m, p.k}).to(type);
    const torch::Tensor b = torch::randn({p.n, p.k}).to(type).t();  // a transposed view, as linear
    for (int i = 0; i < 3; ++i) torch::mm(a, b);
    const int reps = 20;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) torch::mm(a, b);
    bound.bound_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count() /
        reps;
  }
  return bound;
}

}  // namespace metaacl::bench
