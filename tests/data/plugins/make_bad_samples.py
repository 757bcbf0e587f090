#!/usr/bin/env python3
"""Makes the bad-file samples of tests/data/plugins/bad/ from valid files that the plugin tests
write (osgTrilinearPluginsTest, in <build>/tests/plugins/roundtrip_*) and, for attachments and
anchors, from the committed samples tests/data/plugins/v0/attachment-{inline,nested}.*. Run once
when the format changes:  python3 tests/data/plugins/make_bad_samples.py <build>/tests/plugins
[out folder] (default: bad/ beside this script) [settings: only the composition settings
samples, from the files of a build whose serializers write them; strength: only the strength and
border rule samples, likewise]."""
import os
import struct
import sys

src = sys.argv[1]
out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "bad")
os.makedirs(out, exist_ok=True)


def read(name):
    with open(os.path.join(src, "roundtrip_" + name), "rb") as f:
        return f.read()


def write(name, data):
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)


def replace_once(data, old, new):
    assert data.count(old) >= 1, (old, new)
    return data.replace(old, new, 1)


def replace_unique(data, old, new):
    assert data.count(old) == 1, (old, data.count(old))
    return data.replace(old, new)


# The composition settings (version 1 of the osgTrilinear domain): a negative tolerance, NaN, a
# cap of 0, a negative or huge one, a tolerance of 1 (XML). Binary: each setting after its
# presence flag, the tolerance's 8 bytes, the cap's 4.
def settings_samples():
    settings_t = read("DeformationGrid_CompositionSettings.osgt")
    tolerance_t = b"CompositionTolerance 0.0033333333333333331"
    cap_t = b"MaxCompositionResolution 12"
    write("settings-tolerance-negative.osgt",
          replace_unique(settings_t, tolerance_t, b"CompositionTolerance -0.5"))
    write("settings-tolerance-nan.osgt", replace_unique(settings_t, tolerance_t, b"CompositionTolerance nan"))
    write("settings-cap-zero.osgt", replace_unique(settings_t, cap_t, b"MaxCompositionResolution 0"))
    write("settings-cap-negative.osgt", replace_unique(settings_t, cap_t, b"MaxCompositionResolution -3"))
    settings_x = read("TrilinearTransform_CompositionSettings.osgx")
    write("settings-tolerance-one.osgx",
          replace_unique(settings_x, b"\"0.0033333333333333331\"", b"\"1\""))
    settings_b = read("DeformationGrid_CompositionSettings.osgb")
    tolerance_b = b"\x01" + struct.pack("<d", 1.0 / 3.0 * 1e-2)
    cap_b = b"\x01" + struct.pack("<I", 12)
    write("settings-tolerance-nan.osgb",
          replace_unique(settings_b, tolerance_b + cap_b, b"\x01" + struct.pack("<d", float("nan")) + cap_b))
    write("settings-cap-zero.osgb",
          replace_unique(settings_b, tolerance_b + cap_b, tolerance_b + b"\x01" + struct.pack("<I", 0)))
    write("settings-cap-huge.osgb",
          replace_unique(settings_b, tolerance_b + cap_b, tolerance_b + b"\x01" + struct.pack("<I", 0xFFFFFFFF)))


# The strength and the border rule (version 2): a strength past 1, NaN, a border rule that does
# not exist (ASCII and binary: the strength's 8 bytes, the rule's int after its presence flag),
# a border rule on a TrilinearTransform (which has none).
def strength_samples():
    grid_t = read("DeformationGrid_Strength.osgt")
    strength_t = b"Strength 0.24285714285714285"
    write("strength-two.osgt", replace_unique(grid_t, strength_t, b"Strength 2"))
    write("strength-nan.osgt", replace_unique(grid_t, strength_t, b"Strength nan"))
    write("border-unknown.osgt", replace_unique(grid_t, b"BorderRule ZERO", b"BorderRule MIRROR"))
    transform_t = read("TrilinearTransform_Strength.osgt")
    write("border-on-transform.osgt",
          replace_unique(transform_t, b"  Strength 0.33333333333333331 \n",
                         b"  Strength 0.33333333333333331 \n  BorderRule CLAMPED \n"))
    grid_b = read("DeformationGrid_Strength.osgb")
    strength_b = b"\x01" + struct.pack("<d", 0.1 + 1.0 / 7.0)
    rule_b = b"\x01" + struct.pack("<i", 2)
    write("strength-negative.osgb",
          replace_unique(grid_b, strength_b + rule_b, b"\x01" + struct.pack("<d", -0.25) + rule_b))
    write("border-unknown.osgb",
          replace_unique(grid_b, strength_b + rule_b, strength_b + b"\x01" + struct.pack("<i", 5)))


if len(sys.argv) > 3 and sys.argv[3] == "settings":
    settings_samples()
    sys.exit(0)

if len(sys.argv) > 3 and sys.argv[3] == "strength":
    strength_samples()
    sys.exit(0)


# ASCII, from a 2x3x4 grid with 60 control points.
grid_t = read("DeformationGrid_ControlPoints.osgt")
lines = grid_t.split(b"\n")
first = next(i for i, l in enumerate(lines) if b"ControlPoints 60" in l) + 1
write("truncated-points.osgt", b"\n".join(lines[: first + 10]) + b"\n    0.25 0.")
write("points-short-list.osgt", b"\n".join(lines[:first] + lines[first + 5 :]))
write("points-count-mismatch.osgt", replace_once(grid_t, b"ControlPoints 60", b"ControlPoints 8"))
write("points-count-huge.osgt",
      replace_once(grid_t, b"ControlPoints 60", b"ControlPoints 4294967295"))
nan_lines = list(lines)
nan_lines[first + 3] = b"    0.5 nan 0.25 "
write("points-nan.osgt", b"\n".join(nan_lines))
write("resolution-zero.osgt", replace_once(grid_t, b"Resolution 2 3 4", b"Resolution 2 0 4"))
write("resolution-negative.osgt", replace_once(grid_t, b"Resolution 2 3 4", b"Resolution 2 -3 4"))
write("resolution-per-axis-cap.osgt",
      replace_once(grid_t, b"Resolution 2 3 4", b"Resolution 2 3 100000"))
write("resolution-gigabytes.osgt",
      replace_once(grid_t, b"Resolution 2 3 4", b"Resolution 1000 1000 1000"))

domain_t = read("DeformationGrid_Domain.osgt")
dom = b"Domain -1.5 -2.25 0.125 3 0.33333333333333331 7"
write("domain-empty.osgt", replace_once(domain_t, dom, b"Domain 3 0.33333333333333331 7 -1.5 -2.25 0.125"))
write("domain-zero-extent.osgt", replace_once(domain_t, dom, b"Domain -1.5 -2.25 0.125 -1.5 0.33333333333333331 7"))
write("domain-inf.osgt", replace_once(domain_t, dom, b"Domain -1.5 -2.25 0.125 inf 0.33333333333333331 7"))

tt_domain_t = read("TrilinearTransform_Domain.osgt")
write("transform-domain-empty.osgt",
      replace_once(tt_domain_t, dom, b"Domain -1.5 -2.25 7 3 0.33333333333333331 0.125"))
tl = tt_domain_t.split(b"\n")
c = next(i for i, l in enumerate(tl) if b"Corners 8" in l)
tl[c] = tl[c].replace(b"Corners 8", b"Corners 7")
del tl[c + 1]
write("corners-7.osgt", b"\n".join(tl))

mode_t = read("TrilinearTransform_EvaluationMode.osgt")
write("mode-unknown.osgt", replace_once(mode_t, b"EvaluationMode HARDWARE", b"EvaluationMode FAST"))

# Binary, from the same files.
grid_b = read("DeformationGrid_ControlPoints.osgb")
res = struct.pack("<3i", 2, 3, 4)
count = b"\x01" + struct.pack("<I", 60)
write("truncated-points.osgb", grid_b[: len(grid_b) * 6 // 10])
write("points-count-mismatch.osgb", replace_once(grid_b, res + count, res + b"\x01" + struct.pack("<I", 8)))
write("points-count-huge.osgb", replace_once(grid_b, res + count, res + b"\x01" + struct.pack("<I", 0xFFFFFFFF)))
write("resolution-negative.osgb", replace_once(grid_b, res, struct.pack("<3i", 2, -3, 4)))
write("resolution-gigabytes.osgb", replace_once(grid_b, res, struct.pack("<3i", 1000, 1000, 1000)))
at = grid_b.index(res + count) + len(res + count)
# Past the bracket of the point list: replace the x of the third point by NaN.
p = grid_b.index(struct.pack("<d", 1.1122589405730869), at)
write("points-nan.osgb", grid_b[:p] + struct.pack("<d", float("nan")) + grid_b[p + 8 :])
p_nan = p

domain_b = read("DeformationGrid_Domain.osgb")
lo, hi = struct.pack("<3d", -1.5, -2.25, 0.125), struct.pack("<3d", 3.0, 1.0 / 3.0, 7.0)
write("domain-empty.osgb", replace_once(domain_b, lo + hi, hi + lo))

tt_domain_b = read("TrilinearTransform_Domain.osgb")
corners = b"\x01" + struct.pack("<I", 8)
write("corners-9.osgb", replace_once(tt_domain_b, hi + corners, hi + b"\x01" + struct.pack("<I", 9)))
p = tt_domain_b.index(struct.pack("<d", 1.0), tt_domain_b.index(hi + corners))
write("corners-inf.osgb", tt_domain_b[:p] + struct.pack("<d", float("inf")) + tt_domain_b[p + 8 :])

mode_b = read("TrilinearTransform_EvaluationMode.osgb")
mode = b"\x01" + struct.pack("<i", 1) + b"\x00\x01" + struct.pack("<I", 8)
write("mode-unknown.osgb", replace_once(mode_b, mode, b"\x01" + struct.pack("<i", 7) + b"\x00\x01" + struct.pack("<I", 8)))
# Finite values beyond math::MaxCoordinate (1e30): a 1.2e308 control point made a Catmull-Rom
# grid evaluate to NaN (found by the fuzzer).
huge_lines = list(lines)
huge_lines[first + 3] = b"    0.5 1.2e+308 0.25 "
write("points-huge.osgt", b"\n".join(huge_lines))
write("points-huge.osgb", grid_b[:p_nan] + struct.pack("<d", -3.1e231) + grid_b[p_nan + 8 :])
write("domain-huge.osgt", replace_once(domain_t, dom, b"Domain -1.7e308 -2.25 0.125 1.7e308 0.33333333333333331 7"))
write("corners-huge.osgb", tt_domain_b[:p] + struct.pack("<d", 1e31) + tt_domain_b[p + 8 :])

# Attachments: the inline anchor array (plain numbers) and the nested Anchor objects of older
# files, from the committed valid samples (anchor 0 on vertices 0 1 6 at (0, 1/3, 1/2), its
# tangent point at (0, 2/7, 5/7); 3 x 2 anchors).
v0 = os.path.join(os.path.dirname(os.path.abspath(__file__)), "v0")


def sample(name):
    with open(os.path.join(v0, name), "rb") as f:
        return f.read()



inline_t = sample("attachment-inline.osgt")
first_t = b"0 1 6 0 0.33333333333333331 0.5 0 0.2857142857142857 0.7142857142857143"
write("anchor-position-zero-sum.osgt",
      replace_unique(inline_t, first_t, b"0 1 6 0 0 0 0 0.2857142857142857 0.7142857142857143"))
write("anchor-vertex-word.osgt", replace_unique(inline_t, first_t, b"0 one" + first_t[3:]))
write("anchors-count-huge.osgt",
      replace_unique(inline_t, b"Anchors INLINE 3 2 {", b"Anchors INLINE 3 4000000000 {"))
write("anchors-marker-unknown.osgt",
      replace_unique(inline_t, b"Anchors INLINE 3 2 {", b"Anchors INLINED 3 2 {"))
il = inline_t.split(b"\n")
a0 = next(i for i, l in enumerate(il) if b"Anchors INLINE" in l) + 1
write("anchors-short-list.osgt", b"\n".join(il[: a0 + 4] + il[a0 + 6 :]))

inline_b = sample("attachment-inline.osgb")
head = struct.pack("<3I", 0xFFFFFFFF, 3, 2)
write("anchors-count-huge.osgb",
      replace_unique(inline_b, head, struct.pack("<3I", 0xFFFFFFFF, 100000, 100000)))
anchor0 = head + struct.pack("<3I", 0, 1, 6)
position = struct.pack("<3d", 0.0, 1.0 / 3.0, 0.5)
tangent_x = struct.pack("<d", 0.0)
write("anchor-tangent-nan.osgb",
      replace_unique(inline_b, anchor0 + position + tangent_x,
                     anchor0 + position + struct.pack("<d", float("nan"))))
write("anchor-position-huge.osgb",
      replace_unique(inline_b, anchor0 + position,
                     anchor0 + struct.pack("<3d", 0.0, 1e31, 0.5)))
write("anchor-position-relative-zero-sum.osgb",
      replace_unique(inline_b, anchor0 + position,
                     anchor0 + struct.pack("<3d", 1e20, -1e20, 1.0)))
p = inline_b.index(head) + len(head) + 3 * (12 + 48) + 20
write("anchors-truncated.osgb", inline_b[:p])

nested_t = sample("attachment-nested.osgt")
write("anchor-nested-position-zero-sum.osgt",
      replace_once(nested_t, b"Position 0 0.33333333333333331 0.5", b"Position 0 0 0"))
write("anchor-nested-vertex-word.osgt",
      replace_once(nested_t, b"Vertices 0 1 6", b"Vertices 0 x 6"))
nested_b = sample("attachment-nested.osgb")
nested_anchor0 = struct.pack("<3I", 0, 1, 6) + b"\x01" + position + b"\x01"
write("anchor-nested-tangent-inf.osgb",
      replace_unique(nested_b, nested_anchor0 + tangent_x,
                     nested_anchor0 + struct.pack("<d", float("inf"))))
write("anchors-nested-count-huge.osgb",
      replace_unique(nested_b, b"\x01" + struct.pack("<II", 3, 2),
                     b"\x01" + struct.pack("<II", 3, 100000)))

# A grid whose resolution is not 1x1x1 without its ControlPoints: refused before the 2.5 million
# identity points of 2x832x1024 are made. Binary: the points' presence flag cleared, the list cut
# and the object's block size (after its class name) patched to the shorter file.
write("grid-without-points.osgt",
      b"\n".join(lines[: first - 1] + [l for l in lines[first - 1 :] if l.startswith(b"}")][-1:])
      .replace(b"Resolution 2 3 4", b"Resolution 2 832 1024") + b"\n")
flag = grid_b.index(res + count) + len(res)
end = flag + len(count) + 8 + 60 * 24  # the count, the list's block size, the points
cut = grid_b[:flag] + b"\x00" + grid_b[end:]
cut = cut.replace(res, struct.pack("<3i", 2, 832, 1024), 1)
name = b"osgTrilinear::DeformationGrid"
size_at = cut.index(name) + len(name)
write("grid-without-points.osgb",
      cut[:size_at] + struct.pack("<q", len(cut) - size_at) + cut[size_at + 8 :])

# UpdateLattice: a pose name whose size word is 2 GB (osgDB's readWrappedString would allocate it
# before reading), from the binary file of the keyframed-lattice test.
with open(os.path.join(src, "Formats_KeyframedLatticeFile_RoundTripPlaysThePosesAtTheKeyedTimes_osgb_"
                       "keyed.osgb"), "rb") as f:
    keyed_b = f.read()
at = keyed_b.index(struct.pack("<i", 4) + b"bend", keyed_b.index(b"osgTrilinear::UpdateLattice"))
write("pose-name-huge.osgb", keyed_b[:at] + struct.pack("<i", 0x7FFFFFF0) + keyed_b[at + 4 :])

# A text file that ends inside a pose name (osgDB's readWrappedString loops there for ever).
with open(os.path.join(src, "Formats_KeyframedLatticeFile_RoundTripPlaysThePosesAtTheKeyedTimes_osgt_"
                       "keyed.osgt"), "rb") as f:
    keyed_t = f.read()
at = keyed_t.index(b'"bend"', keyed_t.index(b"osgTrilinear::UpdateLattice"))
write("pose-name-unterminated.osgt", keyed_t[: at + 4])

settings_samples()
strength_samples()
print("wrote", len(os.listdir(out)), "samples into", out)
