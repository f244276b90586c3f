"""What every LIGGGHTS input that nearbed writes begins with (the coupled cases, the stability
map's runs, the tests' scripts): SI units, spheres with their radius, density and angular
velocity, atoms found by their tag (map array) and not re-sorted in memory, newton off (the
granular pair styles require it) and the velocities of ghost atoms (the contact damping reads
them). PREAMBLE is a str.format template of `boundary`."""

PREAMBLE = """\
units si
atom_style sphere
atom_modify map array sort 0 0
boundary {boundary}
newton off
communicate single vel yes
"""
