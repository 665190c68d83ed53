# blender_readback.py: run inside Blender: loads an EXR and prints its type and the passes Blender sees.
import bpy, sys
path = sys.argv[sys.argv.index("--") + 1]
img = bpy.data.images.load(path)
n = len(img.pixels)
print("TYPE", img.type, img.size[0], img.size[1], n)
scene = bpy.context.scene
scene.use_nodes = True
node = scene.node_tree.nodes.new("CompositorNodeImage")
node.image = img
print("OUTPUTS", "|".join(o.name for o in node.outputs if o.enabled))
