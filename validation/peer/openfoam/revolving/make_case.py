#!/usr/bin/python3
"""Write an OpenFOAM v1912 case of freeflight's revolving_wing (one wing, no body).

  make_case.py CASE_DIR KINEMATICS_CSV --mesh coarse|medium|fine --motion project|clean|general [--dt DT]
               [--end T_OVER_T] [--half H] [--wake-sphere RADIUS[:LEVEL] ...] [--amplitude DEG] [--pitch DEG]

Non-dimensional: c_m = 1, u_ref = 2 Phi R f = 1 (so t_ref = c_m / u_ref), rho = 1, nu = 1 / Re.
Mesh frame = the wing frame at zero angles (README.md): X = x_w (vertical, leading edge up at zero feathering),
Y = y_w (span, hinge at the origin), Z = z_w (forward). The whole mesh moves as a solid body
(tabulated6DoFMotion, CofG at the hinge): rotation Rx(80 - phi) Ry(psi) (phi positional, psi feathering,
degrees; the 80 deg azimuth offset makes the start pose the identity), and with --motion project the
hinge's translation from freeflight's body oscillation (body_offset of kinematics.csv); --motion clean
keeps the hinge fixed (a pure revolving wing).

--motion general: any kinematics of freeflight's export (positional phi, elevation theta, feathering psi of the
right wing, the stroke plane's ASPA and the body angle --pitch held constant, the hinge fixed: the tethered fly
with its body fixed). The mesh frame F is then the wing frame at zero angles, in which freeflight's
R_SW = Rz(-phi) Rx(-theta) Ry(-psi) R0 (docs/frames.md) reads R_F = Rx(-phi) Rz(-theta) Ry(psi). The STL is
placed at the pose of t = 0, R_F(0), and the table holds R_F(t) R_F(0)^T as OpenFOAM's Euler angles
(a b c) = Rx(a) Ry(b) Rz(c) (checked with moveDynamicMesh on a one-cell mesh: 5e-12). The constant matrix from F
to freeflight's global axes, R_GB Ry(ASPA) R0, is written to case_info.txt (R_G_mesh).
--amplitude sets u_ref = 2 Phi R f (the case's schedule amplitude; 160 deg for revolving_wing.yaml).

--stokes T: Stokes' first problem instead (freeflight's cases/validation/stokes_wing.yaml): the mesh static,
the wing at rest in its own frame, the stream U = 1 along the span (+Y) everywhere at t = 0 and at the far
boundary, to t = T c_m / U (the kinematics file is not read; Re = u_ref c_m / nu as for the flapping runs).
"""
import argparse
import math
import os
import shutil
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import wing  # noqa: E402

C_M, R_WING, F_HZ, NU = 0.80e-3, 2.39e-3, 218.0, 1.5e-5
PHI_AMP = math.radians(160.0)
U_REF = 2 * PHI_AMP * R_WING * F_HZ
T_REF = C_M / U_REF
RE = U_REF * C_M / NU


def set_amplitude(deg):
    """u_ref = 2 Phi R f for a schedule amplitude of deg (the module's U_REF, T_REF, RE)."""
    global PHI_AMP, U_REF, T_REF, RE
    PHI_AMP = math.radians(deg)
    U_REF = 2 * PHI_AMP * R_WING * F_HZ
    T_REF = C_M / U_REF
    RE = U_REF * C_M / NU
PHI0 = 80.0   # positional angle at t = 0 (deg)
PITCH = math.radians(50.0)   # body angle; ASPA 50 makes the stroke plane horizontal (R_GS = I)

# mesh levels: background h0 = 1 c_m; level n has h = 2^-n
MESHES = {
    #          surface, (distance, level) shells,                       wake cylinders (radius, half-height, level)
    "coarse": dict(surf=5, dist=[(0.08, 5), (0.3, 4), (1.0, 3)], cyl=[(4.5, 2.0, 2)], dt=0.02),
    "medium": dict(surf=6, dist=[(0.04, 6), (0.15, 5), (0.4, 4), (1.2, 3)], cyl=[(4.5, 2.0, 2), (4.0, 1.2, 3)],
                   dt=0.01),
    "fine": dict(surf=7, dist=[(0.02, 7), (0.08, 6), (0.25, 5), (0.6, 4), (1.5, 3)],
                 cyl=[(4.5, 2.0, 2), (4.0, 1.2, 3)], dt=0.005),
}

HEADER = """/*--------------------------------*- C++ -*----------------------------------*\\
  OpenFOAM v1912 (Debian openfoam package); written by research/openfoam/revolving/make_case.py
\\*---------------------------------------------------------------------------*/
FoamFile
{{
    version     2.0;
    format      ascii;
    class       {cls};
    location    "{loc}";
    object      {obj};
}}
"""


def write(case, rel, body, cls="dictionary"):
    p = case / rel
    p.parent.mkdir(parents=True, exist_ok=True)
    loc, obj = str(Path(rel).parent), Path(rel).name
    p.write_text(HEADER.format(cls=cls, loc=loc, obj=obj) + body)


def rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


# freeflight's R0 (docs/frames.md): x_w -> z_s, y_w -> -y_s, z_w -> x_s (columns: the images)
R0 = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])


def wing_rotation_F(phi, theta, psi):
    """The right wing's rotation in the mesh frame F (radians): R0^T Rz(-phi) Rx(-theta) Ry(-psi) R0."""
    return rx(-phi) @ rz(-theta) @ ry(psi)


def euler_xyz(R):
    """(a, b, c) with R = Rx(a) Ry(b) Rz(c), radians."""
    b = math.asin(max(-1.0, min(1.0, R[0, 2])))
    a = math.atan2(-R[1, 2], R[2, 2])
    c = math.atan2(-R[0, 1], R[0, 0])
    return a, b, c


def general_motion(kin_csv, pitch_deg):
    """Table rows (t, translation 0, Euler angles in degrees, unwrapped), R_F(0), R_G_mesh."""
    d = np.genfromtxt(kin_csv, delimiter=",", names=True, skip_header=1)
    t = d["t"] / T_REF
    phi, th, psi = (np.radians(d[k]) for k in ("right_positional_deg", "right_elevation_deg", "right_feathering_deg"))
    aspa = np.radians(d["aspa_deg"])
    if np.ptp(aspa) > 1e-12:
        sys.exit("make_case.py: --motion general needs a constant ASPA")
    R_start = wing_rotation_F(phi[0], th[0], psi[0])
    ang = np.empty((len(t), 3))
    for i in range(len(t)):
        R = wing_rotation_F(phi[i], th[i], psi[i]) @ R_start.T
        ang[i] = euler_xyz(R)
        if abs(ang[i, 1]) > math.radians(80.0):
            sys.exit(f"make_case.py: the Euler angle b reaches {math.degrees(ang[i, 1]):.1f} deg at t/T "
                     f"{d['t_over_T'][i]:.4f}: too near gimbal lock for the table's interpolation")
        Rb = rx(ang[i, 0]) @ ry(ang[i, 1]) @ rz(ang[i, 2])
        assert np.abs(Rb - R).max() < 1e-9
    ang = np.degrees(np.unwrap(ang, axis=0))
    R_GB = ry(-math.radians(pitch_deg))
    R_G_mesh = R_GB @ ry(aspa[0]) @ R0
    lines = [f"{len(t)}", "("]
    for i in range(len(t)):
        lines.append(f"({t[i]:.10g} ((0 0 0) ({ang[i,0]:.10g} {ang[i,1]:.10g} {ang[i,2]:.10g})))")
    lines.append(")")
    return "\n".join(lines) + "\n", R_start, R_G_mesh


def motion_table(kin_csv, mode):
    d = np.genfromtxt(kin_csv, delimiter=",", names=True, skip_header=1)
    t = d["t"] / T_REF
    phi, psi = d["right_positional_deg"], d["right_feathering_deg"]
    if abs(phi[0] - PHI0) > 1e-9:
        sys.exit("make_case.py: expected phi(0) = 80 deg")
    rx, ry = PHI0 - phi, psi
    if mode == "project":
        # hinge displacement: body offset (body axes x', z'), global = Ry(-pitch) body; stroke frame = global;
        # mesh frame = Rx(80 deg) M stroke, M: (x_s, y_s, z_s) -> (z_s, -y_s, x_s)
        ox = (d["body_offset_x"] - d["body_offset_x"][0]) / C_M
        oz = (d["body_offset_z"] - d["body_offset_z"][0]) / C_M
        xg = math.cos(PITCH) * ox - math.sin(PITCH) * oz
        zg = math.sin(PITCH) * ox + math.cos(PITCH) * oz
        s80, c80 = math.sin(math.radians(PHI0)), math.cos(math.radians(PHI0))
        T = np.column_stack([zg, -xg * s80, xg * c80])
    else:
        T = np.zeros((len(t), 3))
    lines = [f"{len(t)}", "("]
    for i in range(len(t)):
        lines.append(f"({t[i]:.10g} (({T[i,0]:.10g} {T[i,1]:.10g} {T[i,2]:.10g}) ({rx[i]:.10g} {ry[i]:.10g} 0)))")
    lines.append(")")
    return "\n".join(lines) + "\n", t


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case", type=Path)
    ap.add_argument("kin", type=Path)
    ap.add_argument("--mesh", choices=MESHES, default="coarse")
    ap.add_argument("--motion", choices=["project", "clean", "general"], default="project")
    ap.add_argument("--amplitude", type=float, default=160.0, help="schedule amplitude (deg): u_ref = 2 Phi R f")
    ap.add_argument("--pitch", type=float, default=50.0, help="body angle (deg), --motion general")
    ap.add_argument("--stokes", type=float, metavar="T", help="Stokes' first problem to t = T (c_m / U)")
    ap.add_argument("--dt", type=float)
    ap.add_argument("--end", type=float, default=0.5, help="end time in t/T")
    ap.add_argument("--half", type=float, default=16.0, help="half-width of the cubic domain (c_m)")
    ap.add_argument("--wake-sphere", action="append", metavar="RADIUS[:LEVEL]",
                    help="replace the mesh's wake cylinders by spheres about the hinge (isotropic: the mesh also "
                         "turns with the feathering), radius in c_m, LEVEL (h = 2^-LEVEL c_m) by default the first "
                         "cylinder's; repeatable (e.g. 4.5 and 3.5:3)")
    a = ap.parse_args()
    set_amplitude(a.amplitude)
    m = MESHES[a.mesh]
    dt = a.dt or m["dt"]
    case = a.case
    if case.exists():
        shutil.rmtree(case)
    (case / "constant" / "triSurface").mkdir(parents=True)
    extra = {}
    if a.stokes:
        wing.write_stl(case / "constant" / "triSurface" / "wing.stl")
        table = "2\n(\n(0 ((0 0 0) (0 0 0)))\n(1e9 ((0 0 0) (0 0 0)))\n)\n"
        extra = dict(R_G_mesh="1 0 0 0 1 0 0 0 1", stokes=a.stokes)
    elif a.motion == "general":
        table, R_start, R_G_mesh = general_motion(a.kin, a.pitch)
        wing.write_stl(case / "constant" / "triSurface" / "wing.stl", rotate=R_start)
        extra = dict(R_start=" ".join(f"{x:.12g}" for x in R_start.ravel()),
                     R_G_mesh=" ".join(f"{x:.12g}" for x in R_G_mesh.ravel()), pitch=a.pitch)
    else:
        wing.write_stl(case / "constant" / "triSurface" / "wing.stl")
        table, t_tab = motion_table(a.kin, a.motion)
        # the mesh frame at t = 0 is the wing frame at phi = 80 deg; the stroke plane is horizontal
        extra = dict(R_G_mesh=" ".join(f"{x:.12g}" for x in (rz(-math.radians(PHI0)) @ R0).ravel()))
    (case / "constant" / "6DoF.dat").write_text(table)
    T_nd = 1.0 / F_HZ / T_REF
    end = a.stokes if a.stokes else a.end * T_nd
    stream = "(0 1 0)" if a.stokes else "(0 0 0)"

    H = a.half
    n0 = int(round(2 * H))
    write(case, "system/blockMeshDict", f"""
convertToMeters 1;
vertices
(
    ({-H} {-H} {-H}) ({H} {-H} {-H}) ({H} {H} {-H}) ({-H} {H} {-H})
    ({-H} {-H} {H}) ({H} {-H} {H}) ({H} {H} {H}) ({-H} {H} {H})
);
blocks ( hex (0 1 2 3 4 5 6 7) ({n0} {n0} {n0}) simpleGrading (1 1 1) );
edges ();
boundary
(
    far {{ type patch; faces ( (0 4 7 3) (1 2 6 5) (0 1 5 4) (3 7 6 2) (0 3 2 1) (4 5 6 7) ); }}
);
mergePatchPairs ();
""")
    write(case, "system/surfaceFeatureExtractDict", """
wing.stl
{
    extractionMethod    extractFromSurface;
    includedAngle       150;
    subsetFeatures { nonManifoldEdges no; openEdges yes; }
    writeObj            no;
}
""")
    geom = ["    wing.stl { type triSurfaceMesh; name wing; }"]
    regions = ["        wing { mode distance; levels ( " + " ".join(f"({d} {l})" for d, l in m["dist"]) + " ); }"]
    if a.wake_sphere:
        sph = [(float(x.split(":")[0]), int(x.split(":")[1]) if ":" in x else m["cyl"][0][2]) for x in a.wake_sphere]
        m = dict(m, cyl=[], sphere=sph)
    for k, (r, hh, lev) in enumerate(m["cyl"]):
        geom.append(f"    wake{k} {{ type searchableCylinder; point1 ({-hh} 0 0); point2 ({hh} 0 0); radius {r}; }}")
        regions.append(f"        wake{k} {{ mode inside; levels ((1e15 {lev})); }}")
    for k, (r, lev) in enumerate(m.get("sphere", [])):
        geom.append(f"    wakeS{k} {{ type searchableSphere; centre (0 0 0); radius {r}; }}")
        regions.append(f"        wakeS{k} {{ mode inside; levels ((1e15 {lev})); }}")
    nl = "\n"
    write(case, "system/snappyHexMeshDict", f"""
castellatedMesh true;
snap            true;
addLayers       false;
geometry
{{
{nl.join(geom)}
}}
castellatedMeshControls
{{
    maxLocalCells 5000000;
    maxGlobalCells 20000000;
    minRefinementCells 0;
    maxLoadUnbalance 0.10;
    nCellsBetweenLevels 3;
    features ( {{ file "wing.eMesh"; level {m['surf']}; }} );
    refinementSurfaces {{ wing {{ level ({m['surf']} {m['surf']}); patchInfo {{ type wall; }} }} }}
    resolveFeatureAngle 30;
    refinementRegions
    {{
{nl.join(regions)}
    }}
    locationInMesh (7.031 -6.973 5.117);
    allowFreeStandingZoneFaces false;
}}
snapControls
{{
    nSmoothPatch 3;
    tolerance 2.0;
    nSolveIter 100;
    nRelaxIter 5;
    nFeatureSnapIter 10;
    implicitFeatureSnap false;
    explicitFeatureSnap true;
    multiRegionFeatureSnap false;
}}
addLayersControls
{{
    relativeSizes true;
    layers {{ }}
    expansionRatio 1.0;
    finalLayerThickness 0.3;
    minThickness 0.1;
    nGrow 0;
    featureAngle 60;
    nRelaxIter 3;
    nSmoothSurfaceNormals 1;
    nSmoothNormals 3;
    nSmoothThickness 10;
    maxFaceThicknessRatio 0.5;
    maxThicknessToMedialRatio 0.3;
    minMedialAxisAngle 90;
    nBufferCellsNoExtrude 0;
    nLayerIter 50;
}}
meshQualityControls
{{
    maxNonOrtho 65;
    maxBoundarySkewness 20;
    maxInternalSkewness 4;
    maxConcave 80;
    minVol 1e-30;
    minTetQuality 1e-30;
    minArea -1;
    minTwist 0.02;
    minDeterminant 0.001;
    minFaceWeight 0.02;
    minVolRatio 0.01;
    minTriangleTwist -1;
    nSmoothScale 4;
    errorReduction 0.75;
}}
mergeTolerance 1e-6;
""")
    write(case, "constant/dynamicMeshDict", """
dynamicFvMesh   dynamicMotionSolverFvMesh;
motionSolverLibs ("libfvMotionSolvers.so");
motionSolver    solidBody;
solidBodyMotionFunction tabulated6DoFMotion;
CofG            (0 0 0);
timeDataFileName "<constant>/6DoF.dat";
""")
    write(case, "constant/transportProperties", f"""
transportModel  Newtonian;
nu              {1.0 / RE:.10g};
""")
    write(case, "constant/turbulenceProperties", "\nsimulationType laminar;\n")
    write(case, "0/U", f"""
dimensions      [0 1 -1 0 0 0 0];
internalField   uniform {stream};
boundaryField
{{
    wing {{ type movingWallVelocity; value uniform (0 0 0); }}
    far  {{ type fixedValue; value uniform {stream}; }}
}}
""", cls="volVectorField")
    write(case, "0/p", """
dimensions      [0 2 -2 0 0 0 0];
internalField   uniform 0;
boundaryField
{
    wing { type zeroGradient; }
    far  { type fixedValue; value uniform 0; }
}
""", cls="volScalarField")
    write(case, "system/controlDict", f"""
application     pimpleFoam;
startFrom       latestTime;
startTime       0;
stopAt          endTime;
endTime         {end:.10g};
deltaT          {dt};
writeControl    adjustableRunTime;
writeInterval   {T_nd / 8:.10g};
purgeWrite      0;
writeFormat     binary;
writePrecision  10;
writeCompression off;
timeFormat      general;
timePrecision   8;
runTimeModifiable false;
adjustTimeStep  false;
functions
{{
    forces
    {{
        type            forces;
        libs            ("libforces.so");
        writeControl    timeStep;
        writeInterval   1;
        patches         (wing);
        rho             rhoInf;
        rhoInf          1;
        CofR            (0 0 0);
        log             false;
    }}
    co
    {{
        type            CourantNo;
        libs            ("libfieldFunctionObjects.so");
        writeControl    writeTime;
    }}
    coStats
    {{
        type            fieldMinMax;
        libs            ("libfieldFunctionObjects.so");
        fields          (Co);
        writeControl    timeStep;
        writeInterval   1;
        log             false;
    }}
    yPlus
    {{
        type            yPlus;
        libs            ("libfieldFunctionObjects.so");
        writeControl    writeTime;
    }}
}}
""")
    write(case, "system/fvSchemes", """
ddtSchemes      { default backward; }
gradSchemes     { default Gauss linear; grad(U) cellLimited Gauss linear 1; }
divSchemes
{
    default         none;
    div(phi,U)      Gauss linearUpwind grad(U);
    div((nuEff*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear limited corrected 0.5; }
interpolationSchemes { default linear; }
snGradSchemes   { default limited corrected 0.5; }
wallDist { method meshWave; }
""")
    write(case, "system/fvSolution", """
solvers
{
    p      { solver GAMG; smoother GaussSeidel; tolerance 1e-7; relTol 0.01; }
    pFinal { $p; relTol 0; }
    "(U|UFinal)" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-8; relTol 0; }
}
PIMPLE
{
    momentumPredictor yes;
    nOuterCorrectors 1;
    nCorrectors 2;
    nNonOrthogonalCorrectors 1;
    correctPhi no;
    moveMeshOuterCorrectors no;
    checkMeshCourantNo yes;
    pRefCell 0;
    pRefValue 0;
}
""")
    write(case, "system/decomposeParDict", "\nnumberOfSubdomains 2;\nmethod simple;\nsimpleCoeffs { n (1 2 1); delta 0.001; }\n")
    info = dict(mesh=a.mesh, motion=a.motion, dt=dt, end_t_over_T=a.end, end=end, T_nd=T_nd, t_ref_s=T_REF,
                u_ref=U_REF, Re=RE, nu=1 / RE, half=H, amplitude=a.amplitude,
                **{k: str(v) for k, v in m.items() if k != "dt"}, **extra)
    (case / "case_info.txt").write_text("".join(f"{k} {v}\n" for k, v in info.items()))
    print("".join(f"{k} {v}\n" for k, v in info.items()), end="")


if __name__ == "__main__":
    main()
