# blender34_passes.py: made blender34_passes.exr (Blender 3.4.1: blender -b --factory-startup -P this; writes /tmp/bl/out.exr).
import bpy
sc = bpy.context.scene
# start from factory: cube at origin, camera, light
sc.render.engine = 'CYCLES'
sc.cycles.samples = 16
sc.cycles.use_denoising = False
sc.cycles.device = 'CPU'
sc.render.resolution_x = 32
sc.render.resolution_y = 24
sc.render.resolution_percentage = 100
sc.world.use_nodes = True
bg = sc.world.node_tree.nodes['Background']
bg.inputs[0].default_value = (0.2, 0.3, 0.5, 1)
bg.inputs[1].default_value = 1.0
vl = sc.view_layers[0]
vl.use_pass_z = True
vl.use_pass_normal = True
vl.use_pass_position = True
vl.use_pass_diffuse_direct = True
vl.use_pass_diffuse_indirect = True
vl.use_pass_diffuse_color = True
vl.use_pass_glossy_direct = True
vl.use_pass_glossy_indirect = True
vl.use_pass_glossy_color = True
vl.use_pass_emit = True
vl.use_pass_environment = True
vl.cycles.denoising_store_passes = True
sc.render.image_settings.file_format = 'OPEN_EXR_MULTILAYER'
sc.render.image_settings.color_depth = '32'
sc.render.filepath = '/tmp/bl/out.exr'
print("VIEWLAYER", vl.name)
bpy.ops.render.render(write_still=True)
