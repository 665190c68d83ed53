# make_blender.py: renders the small genuine Blender 3.4 Cycles multilayer EXRs kept in tests/data.
# Run: blender -b --factory-startup -P tests/data/make_blender.py -- OUTDIR
# (Debian's blender 3.4; CPU Cycles; deterministic seed.) The files are committed so that the
# suite does not need Blender; rerun this to remake them.
import sys
import bpy

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
out = args[0] if args else "."
# Optional: WxH SPP NAME renders one frame of that size instead of the committed set
# (the 1080p speed measurement uses "1920x1080 4 blender34_1080p.exr").
custom = args[1:4] if len(args) >= 4 else None
# "volume" instead: the same scene in a scattering world volume, with Blender's VolumeDir and
# VolumeInd passes (and Transmission) enabled: blender34_volume_4spp.exr and its 256-spp
# reference blender34_volume_ref.exr, for --passes.
volume = args[1:2] == ["volume"]
if volume:
    custom = None

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.seed = 7
scene.cycles.use_denoising = False
scene.cycles.use_adaptive_sampling = False
scene.render.resolution_x, scene.render.resolution_y = (
    map(int, custom[0].split("x")) if custom else (64, 40))
scene.render.resolution_percentage = 100
scene.render.film_transparent = False

# Geometry: a floor, a sphere and a cube, so that normals, positions and depth have edges,
# and part of the frame looks at the sky (background pixels).
bpy.ops.mesh.primitive_plane_add(size=8, location=(0, 0, 0))
floor = bpy.context.object
bpy.ops.mesh.primitive_uv_sphere_add(radius=0.8, location=(-0.8, 0, 0.8))
sphere = bpy.context.object
bpy.ops.object.shade_smooth()
bpy.ops.mesh.primitive_cube_add(size=1.0, location=(1.0, 0.5, 0.5))
cube = bpy.context.object

def material(name, color, rough, checker=False):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    bsdf = m.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = color
    bsdf.inputs["Roughness"].default_value = rough
    if checker:
        tex = m.node_tree.nodes.new("ShaderNodeTexChecker")
        tex.inputs["Scale"].default_value = 6.0
        tex.inputs["Color1"].default_value = (0.8, 0.8, 0.8, 1)
        tex.inputs["Color2"].default_value = (0.1, 0.3, 0.6, 1)
        m.node_tree.links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
    return m

floor.data.materials.append(material("floor", (0.8, 0.8, 0.8, 1), 0.9, checker=True))
sphere.data.materials.append(material("sphere", (0.9, 0.2, 0.1, 1), 0.3))
cube.data.materials.append(material("cube", (0.2, 0.8, 0.3, 1), 0.6))

bpy.ops.object.light_add(type="AREA", location=(0, -1, 4))
bpy.context.object.data.energy = 400
bpy.context.object.data.size = 1.5

world = bpy.data.worlds.new("World")
scene.world = world
world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.3, 0.4, 0.6, 1)
world.node_tree.nodes["Background"].inputs["Strength"].default_value = 1.0
if volume:
    vs = world.node_tree.nodes.new("ShaderNodeVolumeScatter")
    vs.inputs["Density"].default_value = 0.04
    world.node_tree.links.new(vs.outputs["Volume"], world.node_tree.nodes["World Output"].inputs["Volume"])

bpy.ops.object.camera_add(location=(0, -6, 2.2), rotation=(1.35, 0, 0))
scene.camera = bpy.context.object

vl = scene.view_layers[0]
vl.use_pass_combined = True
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
if volume:
    vl.use_pass_transmission_direct = True
    vl.use_pass_transmission_indirect = True
    vl.use_pass_transmission_color = True
    vl.cycles.use_pass_volume_direct = True
    vl.cycles.use_pass_volume_indirect = True

settings = scene.render.image_settings
settings.file_format = "OPEN_EXR_MULTILAYER"
settings.exr_codec = "ZIP"

jobs = ((4, "32", "blender34_4spp.exr"), (4, "16", "blender34_4spp_half.exr"),
        (256, "32", "blender34_ref.exr"))
if custom:
    jobs = ((int(custom[1]), "32", custom[2]),)
if volume:
    jobs = ((4, "32", "blender34_volume_4spp.exr"), (256, "32", "blender34_volume_ref.exr"))
for spp, depth, name in jobs:
    scene.cycles.samples = spp
    settings.color_depth = depth
    scene.render.filepath = out + "/" + name
    bpy.ops.render.render(write_still=True)
