# Manual check (not in CI, Blender is large): import .glb files into Blender
# headless and print their shape keys, the highest vertex of B1 (Blender is
# Z up; glTF Y up) and the animation action.
#   blender -b --python tests/web/blender_check.py -- space.glb anim.glb
import numpy as np
np.bool = bool  # Blender 3.4's glTF importer predates numpy 1.24
import bpy, sys, json
out = {}
for path in sys.argv[sys.argv.index("--") + 1:]:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=path)
    obj = [o for o in bpy.context.scene.objects if o.type == 'MESH'][0]
    keys = obj.data.shape_keys
    b1 = keys.key_blocks["B1"]
    top = max(b1.data, key=lambda d: d.co.z).co
    act = keys.animation_data.action if keys.animation_data else None
    out[path.split('/')[-1]] = {"vertices": len(obj.data.vertices), "shape_keys": [k.name for k in keys.key_blocks],
        "B1_highest_vertex_xyz": [round(c, 4) for c in top],
        "action": act.name if act else None, "frames": list(act.frame_range) if act else None}
print("RESULT " + json.dumps(out))
