#!/usr/bin/env python3
"""Writes the repository's malformed inputs (tests/bad_inputs/<kind>/...).

One file per malformed input class; catalogue.tsv says what each must
produce. The HDF5 classes that start from a valid checkpoint or recording
(truncated, a bad attribute, a wrong shape, ...) are made by the test
program itself at run time (test_bad_inputs.cpp, source "generated").
The fuzz_crash_* files are libFuzzer findings copied as they were found
(not written here). Run from anywhere: python3 tests/bad_inputs/make_inputs.py
"""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def write(rel, data):
    path = os.path.join(HERE, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


# A closed, outward-oriented 3 cm cube (12 triangles), as vertices + faces.
CUBE_V = [(0, 0, 0), (0.03, 0, 0), (0.03, 0.03, 0), (0, 0.03, 0),
          (0, 0, 0.03), (0.03, 0, 0.03), (0.03, 0.03, 0.03), (0, 0.03, 0.03)]
CUBE_F = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4),
          (2, 3, 7), (2, 7, 6), (1, 2, 6), (1, 6, 5), (0, 4, 7), (0, 7, 3)]


def obj(vertices, faces, header="", scale=1.0):
    lines = [header] if header else []
    lines += ["v %r %r %r" % (x * scale, y * scale, z * scale) for x, y, z in vertices]
    lines += ["f " + " ".join(str(i + 1) for i in f) for f in faces]
    return "\n".join(lines) + "\n"


def tet_surface(offset, base):
    """The 4 outward faces of a tetrahedron with corners base..base+3."""
    a, b, c, d = (base + i for i in range(4))
    return [(a, c, b), (a, b, d), (a, d, c), (b, c, d)]


def stl_binary(triangles, header=b"libtofu bad input", count=None):
    h = header.ljust(80, b"\0")[:80]
    n = len(triangles) if count is None else count
    body = b"".join(struct.pack("<12fH", 0, 0, 0, *[c for v in t for c in v], 0) for t in triangles)
    return h + struct.pack("<I", n) + body


def cube_triangles(scale=1.0):
    return [[tuple(c * scale for c in CUBE_V[i]) for i in f] for f in CUBE_F]


def stl_ascii_facet(v, extra=""):
    s = "  facet normal 0 0 0\n    outer loop\n"
    s += "".join("      vertex %r %r %r\n" % p for p in v)
    return s + extra + "    endloop\n  endfacet\n"


# ----------------------------------------------------------------- OBJ
write("obj/empty.obj", "")
write("obj/only_comments.obj", "# nothing but comments\n# and a group\ng cube\n")
write("obj/truncated_vertex.obj", "v 0 0 0\nv 0.03 0\n")
write("obj/truncated_mid_number.obj", obj(CUBE_V, CUBE_F)[:-9])
write("obj/nan_text.obj", "v nan 0 0\n" + obj(CUBE_V, CUBE_F))
write("obj/inf_text.obj", obj(CUBE_V, CUBE_F).replace("v 0.03 0.0 0.0", "v inf 0 0", 1))
write("obj/overflow_number.obj", obj(CUBE_V, CUBE_F).replace("v 0.03 0.0 0.0", "v 1e999 0 0", 1))
write("obj/not_a_number.obj", "v zero 0 0\n" + obj(CUBE_V, CUBE_F))
write("obj/face_one_vertex.obj", obj(CUBE_V, CUBE_F) + "f 1\n")
write("obj/index_zero.obj", obj(CUBE_V, CUBE_F) + "f 0 1 2\n")
write("obj/index_out_of_range.obj", obj(CUBE_V, CUBE_F) + "f 1 2 9\n")
write("obj/billion_vertex_index.obj", obj(CUBE_V, CUBE_F) + "f 1 2 1000000000\n")
write("obj/index_overflow.obj", obj(CUBE_V, CUBE_F) + "f 1 2 99999999999999999999999\n")
write("obj/negative_index_before_first.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n")
write("obj/index_not_a_number.obj", obj(CUBE_V, CUBE_F) + "f 1 2 three\n")
write("obj/repeated_vertex.obj", obj(CUBE_V, CUBE_F[:-1] + [(0, 0, 3)]))
write("obj/zero_area_face.obj", obj(CUBE_V + [(0.015, 0, 0)], CUBE_F + [(0, 8, 1)]))
write("obj/one_triangle.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
write("obj/open_surface.obj", obj(CUBE_V, CUBE_F[:-1]))
# Two tetrahedra sharing one edge: that edge has 4 triangles.
T = [(0, 0, 0), (0.03, 0, 0), (0, 0.03, 0), (0, 0, 0.03)]
T2 = [(0, 0, 0), (0.03, 0, 0), (0, -0.03, 0), (0, 0, -0.03)]
write("obj/non_manifold_edge.obj", obj(T + T2[2:], tet_surface(0, 0) +
                                       [(0, 1, 5), (0, 4, 1), (0, 5, 4), (1, 4, 5)]))
# Two tetrahedra touching at one vertex only (every edge has 2 triangles).
T3 = [(0, 0, 0), (-0.03, 0, 0), (0, -0.03, 0), (0, 0, -0.03)]
write("obj/non_manifold_vertex.obj", obj(T + T3[1:], tet_surface(0, 0) +
                                         [(0, 4, 5), (0, 6, 4), (0, 5, 6), (4, 6, 5)]))
write("obj/inconsistent_orientation.obj", obj(CUBE_V, [(0, 1, 2)] + CUBE_F[1:]))
write("obj/inside_out.obj", obj(CUBE_V, [(a, c, b) for a, b, c in CUBE_F]))
write("obj/huge_coordinates.obj", obj(CUBE_V, CUBE_F, scale=1e300 / 0.03))
write("obj/tiny_coordinates.obj", obj(CUBE_V, CUBE_F, scale=1e-200))
write("obj/ten_km_cube.obj", obj(CUBE_V, CUBE_F, scale=1e4 / 0.03))
write("obj/binary_garbage.obj", bytes((i * 131 + 7) % 256 for i in range(2048)))
write("obj/very_long_line.obj", "v " + "1" * 100000 + " 0 0\n" + obj(CUBE_V, CUBE_F))
write("obj/wrong_extension.txt", obj(CUBE_V, CUBE_F))

# ----------------------------------------------------------------- STL
write("stl/empty.stl", "")
write("stl/ascii_no_facets.stl", "solid empty\nendsolid empty\n")
write("stl/ascii_truncated.stl", "solid t\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n")
write("stl/ascii_nan.stl", "solid n\n" + stl_ascii_facet([(0, 0, 0), (1, 0, 0), (0, 1, 0)]).replace(
    "vertex 1 0 0", "vertex nan 0 0") + "endsolid n\n")
write("stl/ascii_not_a_number.stl", "solid n\n" + stl_ascii_facet([(0, 0, 0), (1, 0, 0), (0, 1, 0)]).replace(
    "vertex 1 0 0", "vertex one 0 0") + "endsolid n\n")
write("stl/ascii_four_vertices.stl", "solid f\n" + stl_ascii_facet(
    [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)]) + "endsolid f\n")
write("stl/ascii_two_vertices.stl", "solid f\n" + stl_ascii_facet([(0, 0, 0), (1, 0, 0)]) + "endsolid f\n")
write("stl/ascii_vertex_two_coordinates.stl", "solid f\n  facet normal 0 0 1\n    outer loop\n"
      "      vertex 0 0\n")
write("stl/ascii_unknown_keyword.stl", "solid u\n  facet normal 0 0 1\n    outer loop\n      vertexx 0 0 0\n")
write("stl/ascii_after_endsolid.stl", "solid a\n" + "".join(stl_ascii_facet(t) for t in cube_triangles()) +
      "endsolid a\nfacet normal 0 0 1\n")
write("stl/ascii_nested_facet.stl", "solid n\n  facet normal 0 0 1\n  facet normal 0 0 1\n")
write("stl/ascii_open_surface.stl", "solid o\n" + "".join(stl_ascii_facet(t) for t in cube_triangles()[:-1]) +
      "endsolid o\n")
write("stl/binary_too_short.stl", b"solid\0" + bytes(40))
write("stl/binary_zero_triangles.stl", stl_binary([]))
write("stl/binary_billion_triangles.stl", stl_binary(cube_triangles(), count=1000000000))
write("stl/binary_truncated.stl", stl_binary(cube_triangles())[:-30])
write("stl/binary_extra_bytes.stl", stl_binary(cube_triangles()) + b"\0" * 7)
write("stl/binary_nan.stl", stl_binary([[(float("nan"), 0, 0), (1, 0, 0), (0, 1, 0)]] + cube_triangles()))
write("stl/binary_inf.stl", stl_binary([[(float("inf"), 0, 0), (1, 0, 0), (0, 1, 0)]] + cube_triangles()))
write("stl/binary_open_surface.stl", stl_binary(cube_triangles()[:-1]))
write("stl/binary_huge_coordinates.stl", stl_binary(cube_triangles(scale=1e38 / 0.03)))
write("stl/binary_header_says_solid.stl", stl_binary(cube_triangles()[:-2], header=b"solid but binary"))

# ----------------------------------------------------------- scene JSON
CUBE_SCENE = '{"object": {"shape": "box", "size": [0.03, 0.03, 0.03]}, "tool": {"preset": "round"}, "duration": 1}'
write("scene/empty.json", "")
write("scene/whitespace.json", " \n\t \n")
write("scene/not_json.json", "object: box\ntool: round\n")
write("scene/truncated.json", CUBE_SCENE[:40])
write("scene/root_array.json", "[1, 2, 3]")
write("scene/root_string.json", '"a scene"')
write("scene/unknown_key.json", '{"objet": {"shape": "box"}}')
write("scene/wrong_type_number.json", '{"tool": {"shape": "cylinder", "radius": "4 mm", "length": 0.05}}')
write("scene/wrong_type_object.json", '{"object": 3}')
write("scene/wrong_type_integer.json", '{"simulation": {"substeps": 1.5}}')
write("scene/negative_radius.json", '{"object": {"shape": "sphere", "radius": -1}}')
write("scene/zero_spacing.json", '{"object": {"shape": "box", "spacing": 0}}')
write("scene/nan_text.json", '{"object": {"shape": "sphere", "radius": NaN}}')
write("scene/infinity_text.json", '{"duration": Infinity}')
write("scene/overflow_number.json", '{"duration": 1e999}')
write("scene/huge_integer.json", '{"simulation": {"substeps": 18446744073709551616}}')
write("scene/huge_ticks.json", '{"duration": 1e300}')
write("scene/deep_nesting_array.json", "[" * 100000 + "]" * 100000)
write("scene/deep_nesting_in_key.json", '{"name": ' + "[" * 100000 + "]" * 100000 + "}")
write("scene/deep_nesting_unclosed.json", '{"description": ' + "{\"a\": " * 50000)
write("scene/invalid_utf8.json", b'{"name": "\xff\xfe bad"}')
write("scene/nul_inside.json", b'{"name": "a\0b"}')
write("scene/duplicate_key.json", '{"duration": 1, "duration": -1}')
write("scene/bad_shape_name.json", '{"object": {"shape": "torus"}}')
write("scene/file_shape_without_file.json", '{"object": {"shape": "file"}}')
write("scene/file_missing_on_disk.json", '{"object": {"shape": "file", "file": "no_such_mesh.obj"}, "duration": 1}')
write("scene/billion_node_box.json", '{"object": {"shape": "box", "size": [10, 10, 10], "spacing": 0.0001}, "duration": 1}')
write("scene/wrong_format_tag.json", '{"format": "tofu-recording"}')
write("scene/future_version.json", '{"version": 99}')
write("scene/hull_with_no_points.json", '{"tool": {"shape": "hull", "points": []}}')
write("scene/waypoints_backwards.json", '{"motion": {"type": "waypoints", "waypoints": ['
      '{"t": 1, "position": [0, 0.05, 0]}, {"t": 0, "position": [0, 0.04, 0]}]}}')
write("scene/device_without_plugin.json", '{"motion": {"type": "device"}}')

# ------------------------------------------------- device config JSON
write("device_config/empty.json", "")
write("device_config/not_json.json", "mode = script")
write("device_config/truncated.json", '{"mode": "script", "press": {"start": [0, 0.0')
write("device_config/root_array.json", "[1, 2]")
write("device_config/root_number.json", "42")
write("device_config/unknown_key.json", '{"mode": "script", "max_forse": 2}')
write("device_config/wrong_type_number.json", '{"max_force": "3.3"}')
write("device_config/wrong_type_bool.json", '{"realtime": 1}')
write("device_config/wrong_type_array.json", '{"workspace_min": [0, "a", 0]}')
write("device_config/short_array.json", '{"workspace_min": [0, 0]}')
write("device_config/negative_max_force.json", '{"max_force": -1}')
write("device_config/zero_rate.json", '{"rate": 0}')
write("device_config/nan_text.json", '{"max_force": NaN}')
write("device_config/overflow_number.json", '{"max_force": 1e999}')
write("device_config/buttons_fraction.json", '{"buttons": 1.5}')
write("device_config/buttons_too_big.json", '{"buttons": 4294967296}')
write("device_config/unknown_mode.json", '{"mode": "telepathy"}')
write("device_config/bad_interpolation.json", '{"interpolation": "cubic"}')
write("device_config/deep_nesting.json", '{"press": ' + "[" * 100000 + "]" * 100000 + "}")
write("device_config/invalid_utf8.json", b'{"mode": "\xc3\x28"}')
write("device_config/waypoints_backwards.json", '{"waypoints": [{"t": 1, "position": [0, 0, 0]}, '
      '{"t": 0, "position": [0, 1, 0]}]}')
write("device_config/waypoint_unknown_key.json", '{"waypoints": [{"t": 0, "pos": [0, 0, 0]}]}')
write("device_config/zero_quaternion_waypoint.json", '{"waypoints": [{"t": 0, "position": [0, 0, 0], '
      '"orientation": [0, 0, 0, 0]}]}')
write("device_config/far_from_unit_quaternion_waypoint.json", '{"waypoints": [{"t": 0, "position": [0, 0, 0]}, '
      '{"t": 1, "position": [0, 0, 0], "orientation": [2, 0, 0, 0]}]}')
write("device_config/press_zero_quaternion.json", '{"press": {"orientation": [0, 0, 0, 0]}}')
write("device_config/press_unknown_key.json", '{"press": {"sped": 1}}')
write("device_config/press_negative_speed.json", '{"press": {"speed": -0.001}}')
write("device_config/replay_without_file.json", '{"mode": "replay"}')
write("device_config/replay_missing_file.json", '{"mode": "replay", "file": "/nonexistent/path.csv"}')
write("device_config/replay_zero_speed.json", '{"mode": "replay", "file": "/nonexistent.csv", "speed": 0}')
write("device_config/coupled_zero_mass.json", '{"mode": "coupled", "mass": 0}')
write("device_config/coupled_zero_quaternion.json", '{"mode": "coupled", "orientation": [0, 0, 0, 0]}')
write("device_config/coupled_user_force_backwards.json", '{"mode": "coupled", "user_force": '
      '[{"t": 1, "force": [0, 0, 0]}, {"t": 0, "force": [0, 1, 0]}]}')
write("device_config/coupled_tiny_rate.json", '{"mode": "coupled", "rate": 1e-6}')
write("device_config/coupled_huge_stiffness.json", '{"mode": "coupled", "mass": 1e-300, "stiffness": 1e300}')

# ------------------------------------------- HDF5 files not made from a valid one
for kind in ("checkpoint", "recording"):
    write(kind + "/empty.h5", "")
    write(kind + "/text.h5", "this is not an HDF5 file\n")
    write(kind + "/hdf5_signature_only.h5", b"\x89HDF\r\n\x1a\n")
    write(kind + "/signature_then_garbage.h5", b"\x89HDF\r\n\x1a\n" + bytes((i * 37 + 11) % 256 for i in range(1024)))
print("bad inputs written under", HERE)
