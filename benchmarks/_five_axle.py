"""A built five-axle truck for the benchmarks: the 6x4 tridem file's vehicle with one drive axle (4x2 tractor).

The European five-axle 40 t combination (docs/model.md, the plausibility
section): a 4x2 tractor and a tridem semitrailer, built from
``examples/vehicles/tractor_6x4_tridem_semitrailer.toml`` by dropping the
rear drive axle and moving the other to 3.0 m behind the tractor's CG.
"""

import pathlib
import tempfile

import vehicle_ss as vs

FILES = pathlib.Path(__file__).resolve().parents[1] / "examples" / "vehicles"


def five_axle_truck():
    """The built 4x2 tractor with a tridem semitrailer (5 axles), a Vehicle."""
    text = (FILES / "tractor_6x4_tridem_semitrailer.toml").read_text()
    blocks = text.split("[[axle]]")
    # blocks[0] is the header and bodies; 1-3 the tractor's axles, 4-6 the trailer's.
    drive = blocks[2].replace("x = -2.4", "x = -3.0")
    text = "[[axle]]".join([blocks[0], blocks[1], drive, *blocks[4:]])
    text = text.replace('name = "6x4 tractor with tridem semitrailer"', 'name = "4x2 tractor with tridem semitrailer"')
    with tempfile.TemporaryDirectory() as folder:
        path = pathlib.Path(folder) / "five_axle.toml"
        path.write_text(text)
        return vs.load_vehicle(path)
