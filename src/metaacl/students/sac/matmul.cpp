#include "metaacl/students/sac/matmul.hpp"

#include <oneapi/dnnl/dnnl.hpp>
#include <unordered_map>

#include "metaacl/core/check.hpp"

namespace metaacl {
namespace {

using dnnl::memory;

memory::data_type data_type(ElementType type) {
  return type == ElementType::kBF16 ? memory::data_type::bf16 : memory::data_type::f32;
}

// A [rows × cols] matrix stored row-major, or its transpose stored row-major.
memory::desc matrix(int rows, int cols, ElementType type, bool transposed) {
  return memory::desc({rows, cols}, data_type(type),
                      transposed ? memory::format_tag::ba : memory::format_tag::ab);
}

const dnnl::engine& cpu_engine() {
  static const dnnl::engine engine(dnnl::engine::kind::cpu, 0);
  return engine;
}

}  // namespace

struct Matmul::Impl {
  dnnl::matmul product;
  // Memory objects and the argument map made once; each run points them at its buffers.
  memory a, b, bias, y;
  std::unordered_map<int, memory> args;
  dnnl::stream stream{cpu_engine()};
};

Matmul::Matmul(const MatmulShape& s) : shape_(s), impl_(std::make_unique<Impl>()) {
  METAACL_CHECK(!s.accumulate || s.output == ElementType::kF32,
                "an accumulating product writes fp32");
  const auto& engine = cpu_engine();
  const memory::desc a = matrix(s.m, s.k, s.inputs, s.transpose_a);
  const memory::desc b = matrix(s.k, s.n, s.inputs, s.transpose_b);
  const memory::desc y = matrix(s.m, s.n, s.output, false);
  const memory::desc bias = s.bias ? matrix(1, s.n, ElementType::kF32, false) : memory::desc();
  dnnl::post_ops post;
  if (s.accumulate) post.append_sum(1.0f);
  if (s.relu) post.append_eltwise(1.0f, dnnl::algorithm::eltwise_relu, 0.0f, 0.0f);
  dnnl::primitive_attr attributes;
  attributes.set_post_ops(post);
  const dnnl::matmul::primitive_desc description(dnnl::matmul::desc(a, b, bias, y), attributes,
                                                 engine);
  impl_->product = dnnl::matmul(description);
  impl_->a = memory(a, engine, DNNL_MEMORY_NONE);
  impl_->b = memory(b, engine, DNNL_MEMORY_NONE);
  impl_->y = memory(y, engine, DNNL_MEMORY_NONE);
  impl_->args = {{DNNL_ARG_SRC, impl_->a}, {DNNL_ARG_WEIGHTS, impl_->b}, {DNNL_ARG_DST, impl_->y}};
  if (s.bias) {
    impl_->bias = memory(bias, engine, DNNL_MEMORY_NONE);
    impl_->args.emplace(DNNL_ARG_BIAS, impl_->bias);
  }
}

Matmul::~Matmul() = default;

void Matmul::run(const void* a, const void* b, const float* bias, void* y) const {
  Impl& p = *impl_;
  p.a.set_data_handle(const_cast<void*>(a));
  p.b.set_data_handle(const_cast<void*>(b));
  p.y.set_data_handle(y);
  if (shape_.bias) p.bias.set_data_handle(const_cast<float*>(bias));
  p.product.execute(p.stream, p.args);
  p.stream.wait();
}

}  // namespace metaacl
