"""The same `arap` morph in numpy/scipy, reusing its sparse factor across t.

Builds the meshes of crates/core/benches/arap.rs (same formulas), factors the
reduced cotangent Laplacian once with scipy's splu and a symmetric ordering
(MMD_AT_PLUS_A), then times one morph at a new t: per-face polar
decompositions (batched numpy), right-hand sides, two triangular solves and
the centroid shift. Prints milliseconds per call, as `bench/arap_compare.sh`
expects. Run: python3 bench/arap_scipy.py
"""
import sys
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla


def meshes(n, dim):
    i, j = np.meshgrid(np.arange(n), np.arange(n))
    x = 4.0 * i.ravel() / (n - 1)
    y = j.ravel() / (n - 1)
    z = 0.2 * np.sin(3.0 * x) * np.cos(2.0 * y)
    phi = x / 4.0 * 2.0
    r = 2.0 - (y - 0.5)
    bx, by = r * np.sin(phi), 2.0 - r * np.cos(phi)
    s, c = np.sin(0.7), np.cos(0.7)
    src = [x, y] + ([z] if dim == 3 else [])
    dst = [c * bx - s * by, s * bx + c * by] + ([0.5 * z + 0.1 * x] if dim == 3 else [])
    v = (np.arange(n - 1)[None, :] + n * np.arange(n - 1)[:, None]).ravel()
    faces = np.concatenate([np.stack([v, v + 1, v + n + 1], 1), np.stack([v, v + n + 1, v + n], 1)])
    return np.stack(src, 1), np.stack(dst, 1), faces


def sumner_frame(p, f):
    e1, e2 = p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]]
    cr = np.cross(e1, e2)
    n = cr / np.sqrt(np.linalg.norm(cr, axis=1))[:, None]
    return np.stack([e1, e2, n], 2)


class Arap:
    def __init__(self, src, faces):
        self.src, self.f, self.dim = src, faces, src.shape[1]
        e1 = src[faces[:, 1]] - src[faces[:, 0]]
        e2 = src[faces[:, 2]] - src[faces[:, 0]]
        g11, g12, g22 = (e1 * e1).sum(1), (e1 * e2).sum(1), (e2 * e2).sum(1)
        det = g11 * g22 - g12 * g12
        self.w = 0.5 * np.sqrt(det)
        g = np.stack([np.stack([g22, -g12], 1), np.stack([-g12, g11], 1)], 1) / det[:, None, None]
        d = np.stack([e1, e2], 2)  # F x dim x 2
        self.p = self.w[:, None, None] * np.einsum("fij,fkj->fik", g, d)  # w G D^T: F x 2 x dim
        if self.dim == 2:
            self.inv = np.linalg.inv(d)
        else:
            self.inv = np.linalg.inv(sumner_frame(src, faces))
        cmat = np.array([[-1.0, 1.0, 0.0], [-1.0, 0.0, 1.0]])
        k = self.w[:, None, None] * np.einsum("ia,fij,jb->fab", cmat, g, cmat)
        nv = len(src)
        rows = np.repeat(faces, 3, axis=1).ravel()
        cols = np.tile(faces, (1, 3)).ravel()
        lap = sp.csc_matrix((k.ravel(), (rows, cols)), shape=(nv, nv))
        self.free = np.arange(1, nv)  # vertex 0 pinned (the grid is connected)
        self.lu = spla.splu(lap[self.free][:, self.free].tocsc(), permc_spec="MMD_AT_PLUS_A")

    def morph(self, dst, t):
        f, dim = self.f, self.dim
        if dim == 2:
            e = np.stack([dst[f[:, 1]] - dst[f[:, 0]], dst[f[:, 2]] - dst[f[:, 0]]], 2)
            a = e @ self.inv
            th = np.arctan2(a[:, 1, 0] - a[:, 0, 1], a[:, 0, 0] + a[:, 1, 1])
            c, s = np.cos(th), np.sin(th)
            rt = np.stack([np.stack([c, s], 1), np.stack([-s, c], 1)], 1)  # R(-theta)
            sym = rt @ a
            sym = 0.5 * (sym + sym.transpose(0, 2, 1))
            # (This grid needs no unwrapping: its angles stay within pi.)
            ct, st = np.cos(t * th), np.sin(t * th)
            rot = np.stack([np.stack([ct, -st], 1), np.stack([st, ct], 1)], 1)
        else:
            q = sumner_frame(dst, f) @ self.inv
            u, sv, vt = np.linalg.svd(q)
            r = u @ vt
            sym = r.transpose(0, 2, 1) @ q
            sym = 0.5 * (sym + sym.transpose(0, 2, 1))
            # slerp from I: R(t) = exp(t log R), by the axis-angle form.
            ang = np.arccos(np.clip((np.trace(r, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0))
            ax = np.stack([r[:, 2, 1] - r[:, 1, 2], r[:, 0, 2] - r[:, 2, 0], r[:, 1, 0] - r[:, 0, 1]], 1)
            ax /= np.maximum(np.linalg.norm(ax, axis=1), 1e-300)[:, None]
            kx = np.zeros((len(f), 3, 3))
            kx[:, 0, 1], kx[:, 0, 2], kx[:, 1, 2] = -ax[:, 2], ax[:, 1], -ax[:, 0]
            kx = kx - kx.transpose(0, 2, 1)
            ta = t * ang
            rot = np.eye(3) + np.sin(ta)[:, None, None] * kx + (1 - np.cos(ta))[:, None, None] * (kx @ kx)
        at = rot @ ((1.0 - t) * np.eye(dim) + t * sym)
        h = np.einsum("fkd,fcd->fck", self.p, at)  # F x dim x 2
        contrib = np.stack([-h[:, :, 0] - h[:, :, 1], h[:, :, 0], h[:, :, 1]], 2)  # F x dim x 3
        rhs = np.zeros((len(self.src), dim))
        for c in range(dim):
            np.add.at(rhs[:, c], f.ravel(), contrib[:, c, :].ravel())
        x = np.zeros_like(rhs)
        x[self.free] = self.lu.solve(rhs[self.free])
        x += (1 - t) * self.src.mean(0) + t * dst.mean(0) - x.mean(0)
        return x


def main():
    dump = sys.argv[sys.argv.index("--dump") + 1] if "--dump" in sys.argv else None
    print("dim faces cached_ms solves_ms")
    for dim in (2, 3):
        for n in (23, 72, 225):
            src, dst, faces = meshes(n, dim)
            m = Arap(src, faces)
            first = m.morph(dst, 0.37)
            if dump and n == 23:
                np.savetxt(f"{dump}/arap_{dim}d_scipy.txt", first.ravel())
            reps = 20 if n < 200 else 5
            t0 = time.perf_counter()
            for k in range(reps):
                m.morph(dst, 0.3 + 0.01 * k)
            cached = (time.perf_counter() - t0) / reps * 1e3
            rhs = np.ones((len(src) - 1, dim))
            t0 = time.perf_counter()
            for _ in range(reps):
                m.lu.solve(rhs)
            solves = (time.perf_counter() - t0) / reps * 1e3
            print(f"{dim} {len(faces)} {cached:.3f} {solves:.3f}")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
