# blender_fbx.py: a glTF through Blender's own FBX exporter and importer (Debian's Blender 3.4, headless):
# the binary FBX Blender writes, and every bone's head world position as Blender's FBX importer poses it
# at sampled frames, for tests/fbx/fbx_import_test.cpp (anim-import of the same FBX against it).
#
#   blender -b --factory-startup --python blender_fbx.py -- IN.glb OUT.fbx N
#
# stdout: Blender's own banner lines, then one line
#   {"fps": 24, "frames": [F0, ...], "times": [T0, ...], "bones": {"<bone>": [[x, y, z] at frames[0], ...]}}
#
# One Blender run does both: import IN.glb (Blender's glTF importer, which needs numpy; numpy 1.24
# removed numpy.bool, which the 3.4 importer uses, so it is put back), export OUT.fbx (binary, baked
# keys at every frame, no key thinning: the default simplify factor moves bones by 1.9 mm; no leaf
# bones; the texture embedded), then a fresh empty scene imports OUT.fbx and plays its action at N
# whole frames spread over its range, first and last included (at the keys: between them Blender and
# assimp interpolate the Euler curves differently).
#
# Axes: both ways with the same settings (forward -Z, up Y: the FBX is Y up, front +Z, so glTF's axes).
# Blender's world is Z up; every position is printed in glTF's frame, Blender's (x, y, z) as
# (x, z, -y). Units: metres (the factory scene's unit scale 1). Blender's FBX says UnitScaleFactor 1
# (centimetres) and scales its root object (the glTF importer's `Z_UP` empty) by 100.
# Time: the exporter starts each action's take at the action's first frame (time 0 of the FBX is the
# glTF's first key), and the importer puts FBX time 0 at frame 1 (its anim_offset): frame F is FBX time
# (F - 1) / fps, printed in "times".
# Errors: one line `blender_fbx: error: WHERE: message` on stderr; exit 4 when Blender cannot import
# glTF (no numpy: the caller skips), 1 bad input, 2 usage, 5 internal.
import contextlib
import json
import sys

import bpy

PROG = "blender_fbx"
ANIM_OFFSET = 1.0  # the FBX importer's default: FBX time 0 at this frame
AXES = {"axis_forward": "-Z", "axis_up": "Y"}


class Failure(Exception):
    def __init__(self, code, where, message):
        super().__init__(message)
        self.code, self.where = code, where


def import_gltf(path):
    try:
        import numpy
    except ImportError as e:
        raise Failure(4, path, f"Blender cannot import glTF: {e}")
    if "bool" not in vars(numpy):
        numpy.bool = bool  # numpy 1.24 removed it; Blender 3.4's glTF importer still uses it
    bpy.ops.wm.read_factory_settings(use_empty=True)
    try:
        result = bpy.ops.import_scene.gltf(filepath=path)
    except Exception as e:  # the importer's own errors (bad file, missing module)
        raise Failure(4 if isinstance(e, (ImportError, AttributeError)) else 1, path,
                      f"Blender cannot import glTF: {e}")
    if "FINISHED" not in result:
        raise Failure(1, path, f"Blender's glTF importer: {result}")


def export_fbx(path):
    result = bpy.ops.export_scene.fbx(filepath=path, bake_anim=True, bake_anim_simplify_factor=0.0,
                                      add_leaf_bones=False, embed_textures=True, path_mode="COPY", **AXES)
    if "FINISHED" not in result:
        raise Failure(5, path, f"Blender's FBX exporter: {result}")


def bone_heads(path, count):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    result = bpy.ops.import_scene.fbx(filepath=path, anim_offset=ANIM_OFFSET, **AXES)
    if "FINISHED" not in result:
        raise Failure(1, path, f"Blender's FBX importer: {result}")
    scene = bpy.context.scene
    armatures = [o for o in scene.objects if o.type == "ARMATURE"]
    if len(armatures) != 1 or not armatures[0].animation_data or not armatures[0].animation_data.action:
        raise Failure(1, path, f"expected one animated armature, found {len(armatures)}")
    armature = armatures[0]
    first, last = (round(f) for f in armature.animation_data.action.frame_range)
    frames = sorted({round(first + (last - first) * i / max(count - 1, 1)) for i in range(count)})
    fps = scene.render.fps / scene.render.fps_base
    bones = {b.name: [] for b in armature.pose.bones}
    for frame in frames:
        scene.frame_set(frame)
        for b in armature.pose.bones:
            x, y, z = armature.matrix_world @ b.head
            bones[b.name].append([x, z, -y])  # Blender's Z up to glTF's Y up
    times = [(f - ANIM_OFFSET) / fps for f in frames]
    return {"fps": fps, "frames": frames, "times": times, "bones": bones}


def main(argv):
    if len(argv) != 3 or not argv[2].isdigit() or int(argv[2]) < 2:
        raise Failure(2, "usage", "blender -b --factory-startup --python blender_fbx.py -- IN.glb OUT.fbx N (N >= 2)")
    # Blender's operators print progress with print(): to stderr, so stdout holds the one JSON line.
    with contextlib.redirect_stdout(sys.stderr):
        import_gltf(argv[0])
        export_fbx(argv[1])
        report = bone_heads(argv[1], int(argv[2]))
    sys.stdout.write(json.dumps(report) + "\n")
    sys.stdout.flush()


def run():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    try:
        main(argv)
        return 0
    except Failure as e:
        sys.stderr.write(f"{PROG}: error: {e.where}: {e}\n")
        return e.code
    except Exception as e:  # a bug here or in Blender
        sys.stderr.write(f"{PROG}: error: internal: {type(e).__name__}: {e}\n")
        return 5


sys.exit(run())
