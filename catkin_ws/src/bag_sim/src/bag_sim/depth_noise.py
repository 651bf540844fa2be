"""The D435's sensor noise on a clean frame: dropouts on transparent film, at grazing
incidence and on wet glossy ice, Intel's stereo noise in the disparity domain, flying
pixels at depth edges, depth quantization and range limits; and per-pixel colour noise.
Draws from the caller's generator in a fixed order (the same seed gives the same frame)."""
import numpy as np

_NORMAL_FIELD = {}


def apply_depth_noise(z, cl, cam, phys, rng):
    """Measured depth (N,) from the clean frame's true depth `z` (modified in place):
    transparent film first (dropped, or seen through to what lies behind), then the stereo
    model."""
    ti, t2, hit2 = cl["ti"], cl["t2"], cl["hit2"]
    if len(ti):
        u = rng.random(len(ti))
        drop = u < phys["transparent_dropout"]
        through = (~drop) & (u < phys["transparent_dropout"] + phys["transparent_passthrough"])
        zt = z[ti]
        zt[drop] = np.nan
        zt[through] = np.where(hit2[through], t2[through], np.nan)
        z[ti] = zt
    return _stereo_depth(z, cl, cam, phys, rng)


def _stereo_depth(z, cl, cam, phys, rng):
    """Dropouts (grazing incidence, glossy wet ice), stereo noise, flying pixels,
    quantization and range limits on depth `z` (N,)."""
    H, W = cam.height, cam.width
    N = H * W
    cosi = cl["cosi"]
    a0, a1 = phys["slope_dropout_start_deg"], phys["slope_dropout_full_deg"]
    u = rng.random(N, dtype=np.float32)
    drop = np.zeros(N, bool)
    st = np.nonzero(cosi < np.cos(np.radians(a0)))[0]
    if len(st):
        inc = np.degrees(np.arccos(np.clip(cosi[st], 0, 1)))
        drop[st] = u[st] < np.clip((inc - a0) / (a1 - a0), 0, 1) ** 1.5
    gl = cl["gloss"]
    gi = np.nonzero(gl > 0)[0]
    if len(gi):
        # specular saturation: blobs where a glossy surface faces the emitter, plus
        # scattered holes on the wet surface
        blob = _blob_field(rng, H, W).ravel()[gi]
        inc = np.degrees(np.arccos(np.clip(cosi[gi], 0, 1)))
        p_spec = gl[gi] * phys["specular_dropout_max"] * np.exp(-(inc / phys["specular_cone_deg"]) ** 2)
        drop[gi] |= (blob < p_spec) | (u[gi] > 1.0 - gl[gi] * phys["wet_dropout"])
    z[drop] = np.nan
    # Intel's stereo noise in the disparity domain
    fb = cam.fx * cam.baseline
    d = fb / z + cam.subpixel * rng.standard_normal(N, dtype=np.float32)
    z = fb / d
    zi = z.reshape(H, W)
    zi = _flying_pixels(zi, rng, phys["flying_pixel_edge"], phys["flying_pixel_prob"])
    z = zi.ravel()
    z = np.round(z / cam.depth_unit) * cam.depth_unit
    z[(z < cam.min_depth) | (z > cam.max_depth)] = np.nan
    return z


def _blob_field(rng, H, W, cell=6):
    h, w = H // cell + 2, W // cell + 2
    g = rng.uniform(size=(h, w)).astype(np.float32)
    g = np.repeat(np.repeat(g, cell, 0), cell, 1)[:H, :W]
    return g


def colour_noise(rng, N):
    """Per-pixel colour noise: a cached unit-normal field read at a seeded offset."""
    if "cn" not in _NORMAL_FIELD:
        _NORMAL_FIELD["cn"] = np.random.default_rng(99).standard_normal((1 << 22) + 3 * 1024, dtype=np.float32)
    base = _NORMAL_FIELD["cn"]
    n = 3 * N
    if n > len(base) - 1024:
        return rng.standard_normal((N, 3), dtype=np.float32)
    off = int(rng.integers(0, len(base) - n))
    return base[off:off + n].reshape(N, 3)


def _flying_pixels(z, rng, rel, prob):
    """Mixed foreground/background depth at depth discontinuities: a pixel whose
    neighbour is farther by more than `rel`*z gets a depth between the two."""
    zz = np.nan_to_num(z, nan=0.0)
    best = np.zeros_like(zz)
    for a, b in (((slice(None), slice(0, -1)), (slice(None), slice(1, None))),
                 ((slice(None), slice(1, None)), (slice(None), slice(0, -1))),
                 ((slice(0, -1), slice(None)), (slice(1, None), slice(None))),
                 ((slice(1, None), slice(None)), (slice(0, -1), slice(None)))):
        diff = zz[b] - zz[a]
        np.maximum(best[a], np.where(zz[b] > 0, diff, 0), out=best[a])
    edge = (best > rel * zz) & (zz > 0)
    sel = edge & (rng.random(z.shape, dtype=np.float32) < prob)
    out = z.copy()
    out[sel] = zz[sel] + rng.uniform(0.1, 0.9, int(sel.sum())).astype(np.float32) * best[sel]
    return out
