// SPDX-License-Identifier: Apache-2.0
#pragma once
// Writes tiny ONNX models for the inference back end's tests: real weights cannot be
// downloaded here, so the test builds its own model file. ONNX files are protocol buffers; the
// few messages needed (ModelProto, GraphProto, NodeProto, TensorProto, ValueInfoProto) are
// encoded by hand with the wire format's varints and length-delimited fields, following the
// field numbers of onnx.proto.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace flyco::test {

class Proto {
 public:
  Proto& varint(int field, std::uint64_t v) {
    key(field, 0);
    put_varint(v);
    return *this;
  }
  Proto& bytes(int field, const std::string& b) {
    key(field, 2);
    put_varint(b.size());
    out_ += b;
    return *this;
  }
  Proto& message(int field, const Proto& m) { return bytes(field, m.out_); }
  Proto& floats(int field, const std::vector<float>& v) {  // packed repeated float
    std::string raw(v.size() * 4, '\0');
    for (std::size_t i = 0; i < v.size(); ++i) std::memcpy(&raw[4 * i], &v[i], 4);
    return bytes(field, raw);
  }
  const std::string& str() const { return out_; }

 private:
  void key(int field, int wire) { put_varint(std::uint64_t(field) << 3 | std::uint64_t(wire)); }
  void put_varint(std::uint64_t v) {
    while (v >= 0x80) {
      out_ += char((v & 0x7F) | 0x80);
      v >>= 7;
    }
    out_ += char(v);
  }
  std::string out_;
};

constexpr int kFloat = 1;  // TensorProto.DataType.FLOAT

inline Proto tensor_type(const std::vector<std::int64_t>& dims) {
  Proto shape;
  for (std::int64_t d : dims) shape.message(1, Proto().varint(1, std::uint64_t(d)));  // Dimension.dim_value
  Proto tensor;
  tensor.varint(1, kFloat).message(2, shape);  // TypeProto.Tensor: elem_type, shape
  return Proto().message(1, tensor);           // TypeProto.tensor_type
}

inline Proto value_info(const std::string& name, const std::vector<std::int64_t>& dims) {
  return Proto().bytes(1, name).message(2, tensor_type(dims));
}

inline Proto initializer(const std::string& name, const std::vector<std::int64_t>& dims, const std::vector<float>& data) {
  Proto t;
  for (std::int64_t d : dims) t.varint(1, std::uint64_t(d));
  t.varint(2, kFloat).floats(4, data).bytes(8, name);
  return t;
}

// An AttributeProto holding a list of integers (type INTS = 7).
inline Proto ints_attribute(const std::string& name, const std::vector<std::int64_t>& values) {
  Proto a;
  a.bytes(1, name);
  for (std::int64_t v : values) a.varint(8, std::uint64_t(v));
  return a.varint(20, 7);
}

// An AttributeProto holding one integer (type INT = 2).
inline Proto int_attribute(const std::string& name, std::int64_t value) {
  return Proto().bytes(1, name).varint(3, std::uint64_t(value)).varint(20, 2);
}

inline Proto node(const std::string& op, const std::vector<std::string>& inputs, const std::vector<std::string>& outputs,
                  const std::vector<Proto>& attributes = {}) {
  Proto n;
  for (const auto& i : inputs) n.bytes(1, i);
  for (const auto& o : outputs) n.bytes(2, o);
  n.bytes(3, op + "_" + outputs.front()).bytes(4, op);
  for (const auto& a : attributes) n.message(5, a);
  return n;
}

// A one-stage "segmenter" for a size x size RGB input named `input`: a 1x1 convolution that
// scores red against green and blue (after the back end's normalisation), so red objects come
// out with positive logits, written as [1, 1, size, size] to `output`.
inline bool write_red_segmenter(const std::string& path, int size, const std::string& input = "image",
                                const std::string& output = "mask_logits") {
  Proto graph;
  graph.message(1, node("Conv", {input, "w", "b"}, {output}, {ints_attribute("kernel_shape", {1, 1})}));
  graph.bytes(2, "tiny_red_segmenter");
  graph.message(5, initializer("w", {1, 3, 1, 1}, {4.0F, -2.0F, -2.0F}));  // R, G, B (RGB input)
  graph.message(5, initializer("b", {1}, {-1.0F}));
  graph.message(11, value_info(input, {1, 3, size, size}));
  graph.message(12, value_info(output, {1, 1, size, size}));
  Proto model;
  model.varint(1, 7);                                    // ir_version
  model.bytes(2, "flyco-tests");                         // producer_name
  model.message(7, graph);
  model.message(8, Proto().bytes(1, "").varint(2, 11));  // opset_import: default domain, opset 11
  std::ofstream f(path, std::ios::binary);
  f << model.str();
  return bool(f);
}

// Writes a model file (ir 7, opset 11) around `graph`.
inline bool write_model(const std::string& path, const Proto& graph) {
  Proto model;
  model.varint(1, 7).bytes(2, "flyco-tests").message(7, graph).message(8, Proto().bytes(1, "").varint(2, 11));
  std::ofstream f(path, std::ios::binary);
  f << model.str();
  return bool(f);
}

}  // namespace flyco::test
