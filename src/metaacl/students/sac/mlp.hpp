// Mlp: the dense ReLU networks of the SAC agent (π's trunk and heads, Q1, Q2, V, V_targ) as
// plain libtorch tensors, Glorot-uniform weights and zero biases (TF's dense-layer default).
// Only for sac_agent.cpp (it needs libtorch's headers).
#pragma once

#include <torch/torch.h>

#include <cmath>
#include <vector>

namespace metaacl {

// Dense layers as plain tensors: W [out × in], b [out]; ReLU between layers, and after the
// last one when `activate_last` (the policy trunk).
struct Mlp {
  std::vector<torch::Tensor> weights, biases;
  bool activate_last = false;

  Mlp() = default;
  Mlp(int in, const std::vector<int>& hidden, int out, bool activate_last_layer, at::Generator& gen)
      : activate_last(activate_last_layer) {
    std::vector<int> sizes = {in};
    sizes.insert(sizes.end(), hidden.begin(), hidden.end());
    if (out > 0) sizes.push_back(out);
    for (std::size_t i = 0; i + 1 < sizes.size(); ++i) {
      const double limit = std::sqrt(6.0 / (sizes[i] + sizes[i + 1]));  // Glorot uniform
      weights.push_back(torch::empty({sizes[i + 1], sizes[i]}).uniform_(-limit, limit, gen));
      biases.push_back(torch::zeros({sizes[i + 1]}));
    }
    for (auto& p : parameters()) p.set_requires_grad(true);
  }

  // `frozen`: the weights take no gradient (inputs still do), for L_π's Q1(s, ã). With
  // `compute` = bfloat16 the layers run on bfloat16 copies of the input and of the fp32 weights
  // (the gradients flow back through the casts to the fp32 weights) and the output is fp32.
  torch::Tensor forward(torch::Tensor x, bool frozen = false,
                        torch::ScalarType compute = torch::kFloat32) const {
    const bool low_precision = compute != torch::kFloat32;
    if (low_precision) x = x.to(compute);
    for (std::size_t i = 0; i < weights.size(); ++i) {
      torch::Tensor w = frozen ? weights[i].detach() : weights[i];
      torch::Tensor b = frozen ? biases[i].detach() : biases[i];
      if (low_precision) {
        w = w.to(compute);
        b = b.to(compute);
      }
      x = torch::linear(x, w, b);
      // ReLU as threshold(x, 0, 0): the same values and gradient (threshold_backward on x > 0)
      // for every number but NaN, and in libtorch 1.13 several times faster than torch::relu
      // on these shapes (0.04 against 0.3 ms on 1000 × 400, one thread).
      if (i + 1 < weights.size() || activate_last) x = torch::threshold(x, 0.0, 0.0);
    }
    return low_precision ? x.to(torch::kFloat32) : x;
  }

  std::vector<torch::Tensor> parameters() const {
    std::vector<torch::Tensor> all;
    for (std::size_t i = 0; i < weights.size(); ++i) {
      all.push_back(weights[i]);
      all.push_back(biases[i]);
    }
    return all;
  }
};

}  // namespace metaacl
