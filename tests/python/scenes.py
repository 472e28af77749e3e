"""Scenes of the Python module's tests, with the closed forms they are checked against."""
import numpy as np

# A sphere off the axis (so a transposed or flipped image cannot pass), seen by a camera that is
# not square (so swapped width and height cannot either).
SPHERE_CENTRE = np.array([0.3, -0.2, 0.1])
SPHERE = """
[render]
width = 40
height = 30
samples = 1
background = [0.1, 0.2, 0.3]

[camera]
eye = [0.5, 0.8, 5.0]
target = [0, 0, 0]
up = [0, 1, 0]
fov = 40

[[object]]
name = "sphere"
equation = "(x - 0.3)^2 + (y + 0.2)^2 + (z - 0.1)^2 - r^2"
params = { r = 1 }
bounds = { box = [[-2, -2, -2], [2, 2, 2]] }
"""


def camera_rays(eye, target, up, fov_degrees, width, height):
    """Unit directions through the pixel centres, H×W×3, as docs/architecture.md §4 states the
    camera (written out again here, not taken from the renderer)."""
    eye, target, up = (np.asarray(v, dtype=float) for v in (eye, target, up))
    w = (eye - target) / np.linalg.norm(eye - target)
    u = np.cross(up, w)
    u /= np.linalg.norm(u)
    v = np.cross(w, u)
    half = np.tan(np.radians(fov_degrees) / 2)
    i = np.arange(width) + 0.5
    j = np.arange(height) + 0.5
    fx = (2 * i / width - 1) * half * width / height
    fy = (1 - 2 * j / height) * half
    d = fx[None, :, None] * u + fy[:, None, None] * v - w
    return d / np.linalg.norm(d, axis=2, keepdims=True)


def sphere_depth(radius, width=40, height=30):
    """Per pixel: the distance from the eye to the sphere (inf on a miss), the discriminant
    (how far the ray is from grazing) and the ray directions."""
    eye = np.array([0.5, 0.8, 5.0])
    d = camera_rays(eye, [0, 0, 0], [0, 1, 0], 40, width, height)
    oc = eye - SPHERE_CENTRE
    b = d @ oc
    disc = b * b - (oc @ oc - radius * radius)
    t = np.where(disc >= 0, -b - np.sqrt(np.maximum(disc, 0)), np.inf)
    return t, disc, d, eye


def textured_sphere(texture_path):
    """The sphere with a spherical texture: its render needs the image module (zeroset-oiio.so)."""
    material = f'[material.tex]\ndiffuse = {{ texture = "{texture_path}", mapping = "spherical" }}\n'
    return SPHERE.replace('[[object]]', material + '\n[[object]]') + 'material = "tex"\n'
