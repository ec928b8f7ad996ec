"""A synthetic 10,000-particle run directory for timing `cylpack analyze` and `cylpack report`.

Not a physical packing: a jittered lattice (16 x 16 per layer, spacing 12.5 mm, in the paper's
200 x 200 mm box) of L/D = 1 cylinders with random axes, every fifth column an aligned vertical
stack, contacts to lattice neighbours with exponentially distributed forces and random scenario
labels, and one wall contact per bottom particle: the sizes and counts of a real 10k bed
(~30,000 contacts), made in a second instead of a pour. Usage: synthetic_packing.py DIR CYLPACK
"""
import math, os, random, subprocess, sys

out, cylpack = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
os.chdir(out)
random.seed(1)
n_side, spacing = 16, 0.0125
R = 0.005; L = 0.01  # L/D = 1 at d_p = 10 mm: D = d_p (1)^(-1/3) = 0.01
rows, pos = [], []
idx = {}
k = 0
layer = 0
while k < 10000:
    for iy in range(n_side):
        for ix in range(n_side):
            if k >= 10000: break
            column = (ix % 5 == 0 and iy % 5 == 0)
            x = (ix + 0.5) * spacing + (0 if column else random.uniform(-1e-3, 1e-3))
            y = (iy + 0.5) * spacing + (0 if column else random.uniform(-1e-3, 1e-3))
            z = R + layer * (L if column else spacing) + (0 if column else random.uniform(0, 1e-3))
            if column:
                q = (1, 0, 0, 0)
            else:
                u = [random.gauss(0, 1) for _ in range(4)]; nq = math.sqrt(sum(c * c for c in u))
                q = tuple(c / nq for c in u)
            rows.append("%d,%r,%r,%r,%r,%r,%r,%r,%r,%r,0,0,0,0,0,0" % (k, x, y, z, *q, R, L))
            idx[(ix, iy, layer)] = k; pos.append((x, y, z)); k += 1
    layer += 1
open("packing.csv", "w").write("id,x,y,z,qw,qx,qy,qz,R,L,vx,vy,vz,wx,wy,wz\n" + "\n".join(rows) + "\n")
labels = ["face-face", "face-band", "face-edge", "band-band-parallel", "band-band-skewed", "band-edge", "edge-edge"]
c = ["i,j,partner,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz,wall"]
for (ix, iy, lz), i in idx.items():
    for d in ((1, 0, 0), (0, 1, 0), (0, 0, 1)):
        key = ((ix + d[0]) % n_side, (iy + d[1]) % n_side, lz + d[2])
        j = idx.get(key)
        if j is None: continue
        a, b = pos[i], pos[j]
        f = random.expovariate(1.0) * 0.02 * (1 + 0.05 * (40 - lz))
        p = [(a[m] + b[m]) / 2 for m in range(3)]
        c.append("%d,%d,particle,%s,1e-6,%d,%d,%d,%r,%r,%r,%r,0,0,0," % (min(i, j), max(i, j), random.choice(labels), *d, *p, f))
    if lz == 0:
        c.append("%d,-1,wall,face-plane,1e-6,0,0,-1,%r,%r,0,%r,0,0,0,floor" % (i, pos[i][0], pos[i][1], 0.5))
open("contacts.csv", "w").write("\n".join(c) + "\n")
config = subprocess.run([cylpack, "config"], check=True, capture_output=True, text=True).stdout
open("config.toml", "w").write(config)
print("%s: %d particles, %d contacts" % (out, len(rows), len(c) - 1))
