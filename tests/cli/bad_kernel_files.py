"""The kernel declaration files that docs/bad-input.md's rows name: each wrong in one way.

`write(tmp)` writes them into tmp/kernels and returns {key: path} for the table's {key}s.
"""

import os

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FAST = os.path.join(REPO, "shaders", "kernels", "quat_fast.comp")

GOOD = {
    "name": '"mine"',
    "shader": f'"{FAST}"',
    "dim": "3",
    "params": '"quaternion"',
    "flops_per_point": "30",
}

SHADERS = {
    "syntax.comp": "#version 460\n#extension GL_GOOGLE_include_directive : require\n"
    '#define POINT_DIM 3\n#include "points.glsl"\n\n'
    "point_t rotate_point(point_t v) { return v * ; }\n",
    "norotate.comp": "#version 460\n#extension GL_GOOGLE_include_directive : require\n"
    '#define POINT_DIM 3\n#include "points.glsl"\n',
    # Writes one float after the last point of its dispatch, beside its own point.
    "pastend.comp": "#version 460\n#extension GL_GOOGLE_include_directive : require\n"
    '#define POINT_DIM 3\n#include "points.glsl"\n\n'
    "point_t rotate_point(point_t v) {\n"
    "  pc.dst[0].f[pc.count * POINT_STRIDE] = element_t(1.0);\n"
    "  return quat_rotate_fast(pc.params[0], v);\n}\n",
}

# key: the fields changed from GOOD (None drops one), or the file's whole text.
FILES = {
    "kparams": {"params": '"euler_zyx"'},
    "knone": {"params": '"none"'},
    "kmissing": {"flops_per_point": None},
    "ktype": {"dim": '"3"'},
    "kdim": {"dim": "4"},
    "kdimparams": {"dim": "2"},
    "knan": {"error_bound_eps": "nan"},
    "knegative": {"error_bound_eps": "-1.0"},
    "kflops": {"flops_per_point": "0"},
    "kbuiltin": {"name": '"quat_fast"'},
    "kbuild": {"name": '"mat3_descriptors"'},
    "kunknown": {"why": '"a derivation"'},
    "knottoml": "name = \n",
    "knoshader": {"shader": '"missing.comp"'},
    "kfolder": {"shader": '"."'},
    "ksyntax": {"shader": '"syntax.comp"'},
    "knorotate": {"shader": '"norotate.comp"'},
    "kpastend": {"shader": '"pastend.comp"', "name": '"pastend"'},
    "kgood": {},
}


def write(tmp):
    folder = os.path.join(tmp, "kernels")
    os.makedirs(folder)
    for name, text in SHADERS.items():
        with open(os.path.join(folder, name), "w") as f:
            f.write(text)
    paths = {}
    for key, change in FILES.items():
        paths[key] = os.path.join(folder, key + ".toml")
        if isinstance(change, str):
            text = change
        else:
            fields = dict(GOOD, **change)
            text = "".join(f"{k} = {v}\n" for k, v in fields.items() if v is not None)
        with open(paths[key], "w") as f:
            f.write(text)
    return paths
