"""avis: exact hidden-surface rendering.

    import avis
    scene = avis.mesh(vertices, faces)        # or avis.load("mesh.off"), avis.demo()
    img = avis.render(scene, size=(320, 240), aa="exact", shadows="volume")
    img["color"], img["alpha"], img["ids"], img["depth"], img["shadow_mask"]
    vm = avis.visible_map(scene, size=(320, 240))   # vm["area"][id]: exact visible area in px^2
    report = avis.check(scene, size=(64, 48))       # report["pass"]

Every keyword argument is a flag of `avis render` (or `avis check`), with its defaults and checks;
errors raise avis.Error (a ValueError) with the command line's message.
"""
from ._avis import Error, Scene, __version__, check, demo, load, mesh, render, visible_map

__all__ = ["Error", "Scene", "check", "demo", "load", "mesh", "render", "visible_map", "__version__"]
