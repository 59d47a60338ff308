"""Trivial ONNX graphs with exactly the I/O of the GeoPose models (names, float32, dynamic batch), for
the benchmark's ONNX Runtime overhead floor: one call that moves the same tensors and does no math.

    /usr/bin/python3 dotnet/GeoPose.Benchmarks/TrivialGraphs/make_trivial_graphs.py

windowed:  x [B, 35, X] -> y = Flatten(x)[:, :111]
streaming: x [B, X], h, c [9, B, 100] -> y = Concat(x x5)[:, :111], h_out = Identity(h), c_out = Identity(c)
X and the geopose.* metadata (the model constants every GeoPose graph carries, which the loader
requires) are the shipped streaming graph's: run this again after `make ship`.
*-nodes:   the same, with a chain of NODES Relu nodes on x first: as many kernel launches as ORT runs
           for the real graph after its optimisations (its profiler counts 104 for both), each doing
           almost nothing -- the per-node dispatch floor.
"""
from pathlib import Path

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

HERE = Path(__file__).resolve().parent
SHIPPED = HERE.parents[2] / "Packages" / "com.geopose.avatar" / "Runtime" / "Models" / "geopose-streaming.onnx"
_shipped = onnx.load(str(SHIPPED))
X = _shipped.graph.input[0].type.tensor_type.shape.dim[1].dim_value
METADATA = {p.key: p.value for p in _shipped.metadata_props if p.key.startswith("geopose.") and p.key != "geopose.mode"}


def const(name, values):
    return numpy_helper.from_array(np.array(values, dtype=np.int64), name)


def save(graph, name):
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 13)], producer_name="geopose-bench")
    model.ir_version = 7
    mode = "windowed" if "windowed" in name else "streaming"
    onnx.helper.set_model_props(model, {**METADATA, "geopose.mode": mode})
    onnx.checker.check_model(model)
    onnx.save(model, str(HERE / name))


inits = [const("starts", [0]), const("ends", [111]), const("axes", [1])]
x_w = helper.make_tensor_value_info("x", TensorProto.FLOAT, ["B", 35, X])
y = helper.make_tensor_value_info("y", TensorProto.FLOAT, ["B", 111])
save(helper.make_graph([
    helper.make_node("Flatten", ["x"], ["flat"], axis=1),
    helper.make_node("Slice", ["flat", "starts", "ends", "axes"], ["y"]),
], "trivial_windowed", [x_w], [y], inits), "trivial-windowed.onnx")

x_s = helper.make_tensor_value_info("x", TensorProto.FLOAT, ["B", X])
state = lambda n: helper.make_tensor_value_info(n, TensorProto.FLOAT, [9, "B", 100])
save(helper.make_graph([
    helper.make_node("Concat", ["x"] * 5, ["wide"], axis=1),
    helper.make_node("Slice", ["wide", "starts", "ends", "axes"], ["y"]),
    helper.make_node("Identity", ["h"], ["h_out"]),
    helper.make_node("Identity", ["c"], ["c_out"]),
], "trivial_streaming", [x_s, state("h"), state("c")], [y, state("h_out"), state("c_out")], inits),
    "trivial-streaming.onnx")
NODES = 104


def relu_chain(first, n):
    nodes, prev = [], first
    for i in range(n):
        nodes.append(helper.make_node("Relu", [prev], [f"r{i}"]))
        prev = f"r{i}"
    return nodes, prev


chain, last = relu_chain("x", NODES - 2)
save(helper.make_graph(chain + [
    helper.make_node("Flatten", [last], ["flat"], axis=1),
    helper.make_node("Slice", ["flat", "starts", "ends", "axes"], ["y"]),
], "trivial_windowed_nodes", [x_w], [y], inits), "trivial-windowed-nodes.onnx")
chain, last = relu_chain("x", NODES - 4)
save(helper.make_graph(chain + [
    helper.make_node("Concat", [last] * 5, ["wide"], axis=1),
    helper.make_node("Slice", ["wide", "starts", "ends", "axes"], ["y"]),
    helper.make_node("Identity", ["h"], ["h_out"]),
    helper.make_node("Identity", ["c"], ["c_out"]),
], "trivial_streaming_nodes", [x_s, state("h"), state("c")], [y, state("h_out"), state("c_out")], inits),
    "trivial-streaming-nodes.onnx")
print("wrote", HERE / "trivial-windowed.onnx", HERE / "trivial-streaming.onnx")
