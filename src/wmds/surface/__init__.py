"""Driving surfaces: ISO 8608 spectra and classes, profile estimation, 1-D and 2-D generation,
sampling along wheel tracks, and the depth gauge (01-surface.md)."""

# --- 1-D profiles, ISO 8608, depth gauge (owned by the 1-D work) ---
from wmds.surface._depth_gauge import (
    DepthGaugeRelation,
    DepthGaugeResult,
    depth_gauge,
    depth_gauge_relation,
)
from wmds.surface._estimate import ProfileAnalysis, analyze_profile
from wmds.surface._iso8608 import (
    ISO8608_BAND_CYCLES_PER_M,
    ISO8608_CLASSES,
    N0,
    OMEGA0,
    PLATEAU_ALPHA_DEFAULT,
    Iso8608Class,
    class_roughness,
    gd0_from_roughness,
    iso8608_class,
    iso_psd,
    roughness_from_gd0,
    roughness_psd,
)
from wmds.surface._profile import generate_profile, read_profile, write_profile

__all__: list[str] = [
    "ISO8608_BAND_CYCLES_PER_M",
    "ISO8608_CLASSES",
    "N0",
    "OMEGA0",
    "PLATEAU_ALPHA_DEFAULT",
    "DepthGaugeRelation",
    "DepthGaugeResult",
    "Iso8608Class",
    "ProfileAnalysis",
    "analyze_profile",
    "class_roughness",
    "depth_gauge",
    "depth_gauge_relation",
    "gd0_from_roughness",
    "generate_profile",
    "iso8608_class",
    "iso_psd",
    "read_profile",
    "roughness_from_gd0",
    "roughness_psd",
    "write_profile",
]
# --- end 1-D ---

# --- 2-D fields (owned by the 2-D work) ---
from wmds.surface._field import (
    SurfaceField,
    generate_surface_fft,
    load_surface_npz,
    save_surface_npz,
    wheel_track_heights,
)
from wmds.surface._isotropic import isotropic_psd_2d, track_coherence

__all__ += [
    "SurfaceField",
    "generate_surface_fft",
    "isotropic_psd_2d",
    "load_surface_npz",
    "save_surface_npz",
    "track_coherence",
    "wheel_track_heights",
]
from wmds.surface._crg import save_surface_crg
from wmds.surface._grid import GridSurface
from wmds.surface._tracks import DEFAULT_PATH_SPACING_M, path_track_heights

__all__ += ["DEFAULT_PATH_SPACING_M", "GridSurface", "path_track_heights", "save_surface_crg"]
# --- end 2-D ---
