"""The spread of the mixing index over where its samples fall, for one frame of a 120-degree
sector run: RSD of 16 samples of the 600 beads nearest a centre (a bead drawn at random; the
nearest of each bead's three images about the axis, as `dem::mixer::rsd` takes a sample near a
face), for DRAWS sets of centres drawn with SEED.

usage: python3 scripts/rsd_spread.py RUN/vtk/particles_N.vtk [SEED [DRAWS]]

Reads the legacy-VTK frame `meniscus mix` writes (POINTS, then the `type` scalars: 1 the
additive). Prints the additive's share by number and the mean, standard deviation, least and
largest RSD over the draws. Pure Python: about a second a draw for 33,334 beads.
"""
import sys, math, random, heapq
if len(sys.argv) < 2:
    sys.exit(__doc__)
def read_frame(path):
    """Positions [m] and additive flags of a `meniscus mix` particles frame."""
    f = open(path).read().split("\n")
    head = f[4].split() if len(f) > 4 else []
    if head[:1] != ["POINTS"]:
        raise ValueError("line 5 is not POINTS N double: not a meniscus particles frame")
    n = int(head[1])
    pos = [tuple(map(float, l.split())) for l in f[5:5 + n]]
    k = next((k for k, l in enumerate(f) if l.startswith("SCALARS type")), None)
    if k is None:
        raise ValueError("no SCALARS type field (the species of each particle)")
    k += 2 if f[k + 1].startswith("LOOKUP") else 1
    typ = []
    while len(typ) < n:
        typ += list(map(int, f[k].split()))
        k += 1
    return pos, [t == 1 for t in typ]
try:
    pos, add = read_frame(sys.argv[1])
    rng = random.Random(int(sys.argv[2]) if len(sys.argv) > 2 else 1)
    draws = int(sys.argv[3]) if len(sys.argv) > 3 else 40
except (OSError, ValueError, IndexError) as e:
    sys.exit(f"rsd_spread.py: {sys.argv[1]}: {e}")
if draws < 2:
    sys.exit(f"rsd_spread.py: DRAWS = {draws}: need at least 2 for a spread")
n = len(pos)
mean = sum(add) / n
c, s = math.cos(2 * math.pi / 3), math.sin(2 * math.pi / 3)
imgs = [[(x, y, z), (c*x - s*y, s*x + c*y, z), (c*x + s*y, -s*x + c*y, z)] for x, y, z in pos]
out = []
for d in range(draws):
    comp = []
    for _ in range(16):
        cx, cy, cz = pos[rng.randrange(n)]
        d2 = [min((a-cx)**2 + (b-cy)**2 + (e-cz)**2 for a, b, e in im) for im in imgs]
        near = heapq.nsmallest(600, range(n), key=d2.__getitem__)
        comp.append(sum(add[j] for j in near) / 600)
    out.append(math.sqrt(sum((x - mean)**2 for x in comp) / 16) / mean)
m = sum(out) / len(out); sd = math.sqrt(sum((x - m)**2 for x in out) / (len(out) - 1))
print(f"mean additive share {mean:.3f}; RSD over {draws} draws of 16 x 600: mean {m:.3f}, sd {sd:.3f}, min {min(out):.3f}, max {max(out):.3f}")
