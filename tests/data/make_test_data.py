#!/usr/bin/env python3
"""Regenerates the mesh test files in this folder: python3 make_test_data.py (run here)."""
import struct, math
L = 0.03
V = [(x*L, y*L, z*L) for x in (0,1) for y in (0,1) for z in (0,1)]
# index = 4x + 2y + z ; quads CCW from outside
Q = [(0,1,3,2),  # x=0 : normal -x
     (4,6,7,5),  # x=1
     (0,4,5,1),  # y=0
     (2,3,7,6),  # y=1
     (0,2,6,4),  # z=0
     (1,5,7,3)]  # z=1
def check():
    vol=0
    for q in Q:
        for t in [(q[0],q[1],q[2]),(q[0],q[2],q[3])]:
            a,b,c=[V[i] for i in t]
            vol += (a[0]*(b[1]*c[2]-b[2]*c[1]) - a[1]*(b[0]*c[2]-b[2]*c[0]) + a[2]*(b[0]*c[1]-b[1]*c[0]))/6
    return vol
assert abs(check()-L**3) < 1e-12, check()
tris = [t for q in Q for t in [(q[0],q[1],q[2]),(q[0],q[2],q[3])]]
def w(name, s): open(name,'w').write(s)
# quads with v/vt/vn forms, comments, groups
s = "# 3 cm cube, quads, v/vt/vn forms\nmtllib none.mtl\no cube\n" + "".join("v %.17g %.17g %.17g\n"%v for v in V)
s += "vt 0 0\nvn 0 0 1\ns off\n"
forms = ["%d", "%d/1", "%d//1", "%d/1/1"]
for i,q in enumerate(Q):
    s += "f " + " ".join(forms[(i+k)%4] % (v+1) for k,v in enumerate(q)) + "\n"
w("cube.obj", s)
# triangles, negative indices: vertices emitted per face
s = "# 3 cm cube, triangles, negative (relative) indices\n" + "".join("v %.17g %.17g %.17g\n"%v for v in V)
for t in tris:
    s += "f " + " ".join(str(v - 8) for v in t) + "\n"
w("cube_negative.obj", s)
def obj(tl, verts=V, extra=""):
    return extra + "".join("v %.17g %.17g %.17g\n"%v for v in verts) + "".join("f %d %d %d\n"%(a+1,b+1,c+1) for a,b,c in tl)
w("open_cube.obj", "# one triangle missing\n" + obj(tris[:-1]))
w("inside_out.obj", "# every triangle clockwise\n" + obj([(a,c,b) for a,b,c in tris]))
w("flipped_face.obj", "# one triangle reversed\n" + obj(tris[:-1] + [(tris[-1][0], tris[-1][2], tris[-1][1])]))
w("bad_index.obj", "# face refers to vertex 9 of 8\n" + obj(tris[:-1] + [(0,1,8)]))
w("nan_vertex.obj", "v nan 0 0\n" + obj([(a+1,b+1,c+1) for a,b,c in tris]))
w("malformed.obj", obj(tris).replace("f 1 ", "f one ", 1))
# two interpenetrating cubes: each closed and outward, together self-intersecting
V2 = V + [(x+L/2, y+L/2, z+L/2) for (x,y,z) in V]
w("self_intersecting.obj", "# two overlapping cubes\n" + obj(tris + [(a+8,b+8,c+8) for a,b,c in tris], V2))
def normal(t):
    a,b,c=[V[i] for i in t]
    u=[b[k]-a[k] for k in range(3)]; v=[c[k]-a[k] for k in range(3)]
    n=(u[1]*v[2]-u[2]*v[1], u[2]*v[0]-u[0]*v[2], u[0]*v[1]-u[1]*v[0]); l=math.sqrt(sum(x*x for x in n))
    return tuple(x/l for x in n)
s="solid cube\n"
for t in tris:
    s += "  facet normal %g %g %g\n    outer loop\n" % normal(t)
    for i in t: s += "      vertex %.9g %.9g %.9g\n" % V[i]
    s += "    endloop\n  endfacet\n"
s += "endsolid cube\n"
w("cube_ascii.stl", s)
w("malformed_ascii.stl", s.replace("vertex", "vertx", 1))
hdr = b"solid binary cube written by tests/data (header says solid on purpose)".ljust(80, b" ")
body = b"".join(struct.pack("<12fH", *normal(t), *[c for i in t for c in V[i]], 0) for t in tris)
data = hdr + struct.pack("<I", len(tris)) + body
open("cube_binary.stl","wb").write(data)
open("truncated.stl","wb").write(data[:-20])
# icosphere radius 2 cm, 3 subdivisions
t=(1+5**0.5)/2
iv=[(-1,t,0),(1,t,0),(-1,-t,0),(1,-t,0),(0,-1,t),(0,1,t),(0,-1,-t),(0,1,-t),(t,0,-1),(t,0,1),(-t,0,-1),(-t,0,1)]
it=[(0,11,5),(0,5,1),(0,1,7),(0,7,10),(0,10,11),(1,5,9),(5,11,4),(11,10,2),(10,7,6),(7,1,8),(3,9,4),(3,4,2),(3,2,6),(3,6,8),(3,8,9),(4,9,5),(2,4,11),(6,2,10),(8,6,7),(9,8,1)]
iv=[tuple(c/math.sqrt(sum(x*x for x in v)) for c in v) for v in iv]
for _ in range(3):
    cache={}; nt=[]
    def mid(a,b):
        k=(min(a,b),max(a,b))
        if k not in cache:
            m=[(iv[a][i]+iv[b][i])/2 for i in range(3)]; l=math.sqrt(sum(x*x for x in m))
            iv.append(tuple(x/l for x in m)); cache[k]=len(iv)-1
        return cache[k]
    for a,b,c in it:
        ab,bc,ca=mid(a,b),mid(b,c),mid(c,a)
        nt += [(a,ab,ca),(b,bc,ab),(c,ca,bc),(ab,bc,ca)]
    it=nt
R=0.02
iv=[tuple(R*x for x in v) for v in iv]
w("icosphere.obj", "# icosphere, radius 2 cm, %d triangles\n" % len(it) + obj(it, iv))
# L-shaped prism: concave, volume 1.5e-5 m^3
P=[(0,0),(3,0),(3,1),(1,1),(1,3),(0,3)]
c=0.01; h=0.03
V=[(x*c,y*c,0.0) for x,y in P]+[(x*c,y*c,h) for x,y in P]
n=len(P)
caps=[(0,1,2),(0,2,3),(0,3,4),(0,4,5)]
T=[(a+n,b+n,cc+n) for a,b,cc in caps]+[(a,cc,b) for a,b,cc in caps]
for i in range(n):
    j=(i+1)%n
    T+= [(i,j,j+n),(i,j+n,i+n)]
s="# L-shaped prism (concave): L of 3 cm arms, 1 cm thick, 3 cm deep; volume 1.5e-5 m^3\n"
s+="".join("v %.17g %.17g %.17g\n"%v for v in V)+"".join("f %d %d %d\n"%(a+1,b+1,cc+1) for a,b,cc in T)
open("l_prism.obj","w").write(s)
