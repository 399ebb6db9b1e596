#!/usr/bin/env python3
"""The tables of docs/RELIABILITY.md: every class of bad input run through the
release binary, with its exit code and the first line of its message.

    cargo build --release -p solar-uav
    python3 scripts/reliability_tables.py [path/to/solar-uav] > /tmp/tables.md

Works in a scratch folder under /tmp; the CLI test crates/cli/tests/reliability.rs
checks the same classes (exit 2, one line, file/field/value named, nothing left behind).
"""
import json, os, shutil, subprocess, sys, tempfile

B = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else os.path.abspath(
    os.path.join(os.environ.get("CARGO_TARGET_DIR", "target"), "release", "solar-uav"))
os.chdir(tempfile.mkdtemp(prefix="solar-uav-reliability-"))

print("### Scenario files\n")
base=subprocess.run([B,"scenario"],capture_output=True,text=True).stdout
def e(old,new,t=None):
    return lambda t: t.replace(old,new,1)
S=[
 ("missing field", e("weight_n = 25.0  # W, N\n","")),
 ("unknown field (typo)", e("weight_n = 25.0","weight_n = 25.0\nwieght_n = 1.0")),
 ("wrong type", e("weight_n = 25.0","weight_n = \"heavy\"")),
 ("NaN", e("speed_m_s = 15.0","speed_m_s = nan")),
 ("+inf", e("z_up_m = 8000.0","z_up_m = inf")),
 ("-inf", e("z_low_m = 3500.0","z_low_m = -inf")),
 ("zero mass (weight)", e("weight_n = 25.0","weight_n = 0.0")),
 ("negative mass", e("weight_n = 25.0","weight_n = -25.0")),
 ("zero area", e("wing_area_m2 = 0.787","wing_area_m2 = 0.0")),
 ("negative area", e("panel_area_m2 = 0.525","panel_area_m2 = -0.5")),
 ("efficiency above 1", e("motor_efficiency = 0.65","motor_efficiency = 1.2")),
 ("E_0 > E_max", e("e0_wh = 10.0","e0_wh = 25.0")),
 ("reserve ≥ E_0", e("reserve_wh = 0.0","reserve_wh = 10.0")),
 ("K = 0", e("k = 5000","k = 0")),
 ("K absurdly large", e("k = 5000","k = 100000000000")),
 ("K beyond u64", e("k = 5000","k = 99999999999999999999")),
 ("δ = 0", e("delta_s = 120.0","delta_s = 0.0")),
 ("δ < 0", e("delta_s = 120.0","delta_s = -120.0")),
 ("δ absurd", e("delta_s = 120.0","delta_s = 1e6")),
 ("n_μ = 0", e("n_mu = 2","n_mu = 0")),
 ("n_μ negative", e("n_mu = 2","n_mu = -1")),
 ("latitude beyond ±90", e("latitude_deg = -33.87","latitude_deg = -90.5")),
 ("longitude beyond ±180", e("longitude_deg = 151.21","longitude_deg = 181.0")),
 ("invalid date", e("2021-01-01T13:00:00","2021-02-30T13:00:00")),
 ("time with an offset", e("2021-01-01T13:00:00","2021-01-01T13:00:00+11:00")),
 ("TOML datetime instead of a string", e('"2021-01-01T13:00:00"',"2021-01-01T13:00:00")),
 ("year outside the sun model", e("2021-01-01T13:00:00","3001-01-01T13:00:00")),
 ("offset not in quarter hours", e("utc_offset_h = 11.0","utc_offset_h = 5.3")),
 ("offset beyond −12..14", e("utc_offset_h = 11.0","utc_offset_h = 15.0")),
 ("duplicate site names", e('name = "south-west flank"','name = "north-west flank"')),
 ("empty site name", e('name = "south-west flank"','name = ""')),
 ("empty site list", lambda t: "sites = []\n"+t[:t.find("[[sites]]")]),
 ("no site list", lambda t: t[:t.find("[[sites]]")]),
 ("more than 1000 sites", lambda t: t+"".join(f'\n[[sites]]\nname = "x{i}"\nx_m = 20000.0\ny_m = 15000.0\n' for i in range(1000))),
 ("site outside the terrain", e("x_m = 28085.0","x_m = 99085.0")),
 ("site under the ground", e("y_m = 7500.0\n","y_m = 7500.0\nz_m = 1000.0\n")),
 ("depot outside the terrain", e("x_m = 20000.0  # m east","x_m = -5.0")),
 ("depot under the ground", e("z_m = 7850.0","z_m = 6000.0")),
 ("depot closer than d_s", e("z_m = 7850.0","z_m = 7350.0")),
 ("depot above the ceiling", e("ceiling_m = 8000.0","ceiling_m = 7800.0")),
 ("neighbourhood that cannot be entered (too small for d_s)", lambda t: t.replace("height_m = 500.0  # m, cylinder only","height_m = 50.0").replace("radius_m = 2000.0","radius_m = 50.0")),
 ("neighbourhood that cannot be entered (above the ceiling)", e("y_m = 7500.0\n","y_m = 7500.0\nz_m = 8100.0\n")),
 ("d_s = 0", e("safety_distance_m = 100.0","safety_distance_m = 0")),
 ("d_s absurd", e("safety_distance_m = 100.0","safety_distance_m = 1e9")),
 ("airspeed absurd", e("speed_m_s = 15.0","speed_m_s = 1e300")),
 ("airspeed tiny", e("speed_m_s = 15.0","speed_m_s = 1e-300")),
 ("bank angle 90°", e("bank_max_deg = 5.0","bank_max_deg = 90")),
 ("θ_0 beyond θ_max", e("initial_theta_deg = 0.0","initial_theta_deg = 20.0")),
 ("ψ_0 absurd", e('initial_psi_deg = "toward-first-site"','initial_psi_deg = 1e300')),
 ("cloud top below cloud base", e("z_low_m = 3500.0","z_low_m = 9000.0")),
 ("coordinate absurd", e("x_min_m = 0.0","x_min_m = 1e308")),
 ("altitude absurd", e("height_m = 2200.0","height_m = 1e300")),
 ("peak radius tiny", e("radius_m = 1300.0","radius_m = 1e-300")),
 ("synthetic grid too fine", e("cell_size_m = 50.0","cell_size_m = 0.5")),
 ("neighbourhood radius absurd", e("radius_m = 2000.0","radius_m = 1e300")),
 ("sample band above the ceiling", e("horizon_h = 10.0","horizon_h = 10.0\nsample_z_min_m = 9000.0")),
 ("sample band inverted", e("horizon_h = 10.0","horizon_h = 10.0\nsample_z_min_m = 7000.0\nsample_z_max_m = 6000.0")),
 ("leg sample margin not positive", e("horizon_h = 10.0","horizon_h = 10.0\nleg_sample_margin_m = -5.0")),
 ("horizon beyond 48 h", e("horizon_h = 10.0","horizon_h = 49")),
 ("goal bias 1", e("goal_bias = 0.15","goal_bias = 1.0")),
 ("unknown enum value", e('shape = "cylinder"','shape = "cube"')),
 ("terrain file missing", e('source = "synthetic"','source = "esri-ascii"\npath = "nope.asc"')),
 ("terrain source without path", e('source = "synthetic"','source = "esri-ascii"')),
 ("syntax error", e("weight_n = 25.0","weight_n = = 25.0")),
 ("duplicate key", e("weight_n = 25.0","weight_n = 25.0\nweight_n = 26.0")),
 ("empty file", lambda t: ""),
]
def run(args, cwd):
    r=subprocess.run(args,capture_output=True,text=True,cwd=cwd,timeout=120)
    return r.returncode, r.stderr.strip()
def md(s):
    return s.replace("|","\\|").replace("\n"," ⏎ ")
os.makedirs("w",exist_ok=True)
print("| class | exit | message |\n|---|---|---|")
for name,f in S:
    open("w/s.toml","w").write(f(base))
    shutil.rmtree("w/out",ignore_errors=True)
    code,err=run([B,"plan","s.toml","--k","1","--out","out"],"w")
    left=" (**output left behind**)" if os.path.exists("w/out") and code==2 else ""
    err=err if len(err)<400 else err[:400]+" …"
    print(f"| {name} | {code}{left} | `` {md(err)} `` |")

def md(s): return s.replace("|","\\|").replace("\n"," ⏎ ")
def run(args, cwd="w"):
    r=subprocess.run(args,capture_output=True,text=True,cwd=cwd,timeout=120)
    return r.returncode, r.stderr.strip()
def row(name, code, err, maxlen=300):
    first = err.split("\n")[0]
    more = " (+ clap's usage lines)" if "\n" in err else ""
    first = first if len(first)<maxlen else first[:maxlen]+" …"
    print(f"| {name} | {code} | `` {md(first)} ``{more} |")
os.makedirs("w",exist_ok=True)
print("### Command-line flags\n\n| class | exit | message |\n|---|---|---|")
F=[("--k 0",["plan","--k","0","--out","o"]),
 ("--k not a number",["plan","--k","many","--out","o"]),
 ("--seed negative",["plan","--seed=-1","--out","o"]),
 ("--reserve-wh NaN",["plan","--reserve-wh","NaN","--out","o"]),
 ("--reserve-wh above E_0",["plan","--reserve-wh","15","--out","o"]),
 ("--deadline-h negative",["plan","--min-initial-energy","--deadline-h=-1","--out","o"]),
 ("--deadline-h without --min-initial-energy",["plan","--deadline-h","2","--out","o"]),
 ("--time-limit 0",["plan","--time-limit","0","--out","o"]),
 ("--time-limit NaN",["plan","--time-limit","NaN","--out","o"]),
 ("--time-limit beyond a week",["plan","--time-limit","1e9","--out","o"]),
 ("--time-limit with --min-initial-energy",["plan","--time-limit","5","--min-initial-energy","--out","o"]),
 ("--memory-budget-mb 0",["plan","--memory-budget-mb","0","--out","o"]),
 ("over the memory budget (built-in, 100 MiB)",["plan","--memory-budget-mb","100","--out","o"]),
 ("over the memory budget (K = 10⁷)",["plan","--k","10000000","--out","o"]),
 ("unknown flag",["plan","--fast","--out","o"]),
 ("unknown command",["fly"]),
 ("--out is a file",["terrain","--out","/etc/hostname/x.asc"]),
 ("sun --lat beyond 90",["sun","--lat","95","--lon","0","--time","2021-01-01T12:00:00Z"]),
 ("sun --lon beyond 180",["sun","--lat","0","--lon","-181","--time","2021-01-01T12:00:00Z"]),
 ("sun --time not RFC 3339",["sun","--lat","0","--lon","0","--time","noon"]),
 ("sun --time beyond the sun model",["sun","--lat","0","--lon","0","--time","3500-01-01T12:00:00Z"]),
 ("validate: no such folder",["validate","/nonexistent/rrt"]),
]
for name,args in F:
    shutil.rmtree("w/o",ignore_errors=True)
    code,err=run([B]+args)
    row(name, str(code)+(" (**output left**)" if os.path.exists("w/o") else ""), err)
print("\n### ESRI ASCII grids (`terrain.source = \"esri-ascii\"`)\n\n| class | exit | message |\n|---|---|---|")
base=subprocess.run([B,"scenario"],capture_output=True,text=True).stdout
cut=base.find("[terrain]"); end=base.find("[planner]")
open("w/e.toml","w").write(base[:cut]+'[terrain]\nsource = "esri-ascii"\npath = "t.asc"\n\n'+base[end:])
h="ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 10\nNODATA_value -9999\n"
G=[("NODATA cell",h+"1 2 3\n4 -9999 6\n"),("truncated",h+"1 2 3\n4 5\n"),("values after the last row",h+"1 2 3\n4 5 6 7\n"),
 ("not a number",h+"1 2 x\n4 5 6\n"),("NaN height",h+"1 2 nan\n4 5 6\n"),("height beyond ±100 km",h+"1 2 1e39\n4 5 6\n"),
 ("unknown header key","ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\nspacing 1\n1 2\n3 4\n"),
 ("missing header key","ncols 2\nnrows 2\nxllcorner 0\ncellsize 1\n1 2\n3 4\n"),
 ("duplicate header key","ncols 2\nncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 4\n"),
 ("fractional ncols","ncols 2.5\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 4\n"),
 ("cell size 0","ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 0\n1 2\n3 4\n"),
 ("cell size absurd","ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1e-300\n1 2\n3 4\n"),
 ("extent beyond ±10 000 km","ncols 2\nnrows 2\nxllcorner 1e308\nyllcorner 0\ncellsize 1e5\n1 2\n3 4\n"),
 ("grid too large (refused before allocating)","ncols 100000\nnrows 100000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n"),
 ("grid too small","ncols 1\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n"),
 ("non-square cells","ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ndx 1\n1 2\n3 4\n"),
 ("binary garbage","\x7f"*400),
 ("empty file",""),
]
for name,g in G:
    open("w/t.asc","w").write(g)
    shutil.rmtree("w/o",ignore_errors=True)
    code,err=run([B,"plan","e.toml","--k","1","--out","o"])
    err=err.replace(os.path.abspath("w")+"/","")
    row(name, str(code)+(" (**output left**)" if os.path.exists("w/o") else ""), err, 400)

print("\n### Files read by `validate`\n")
def md(s): return s.replace("|","\\|").replace("\n"," ⏎ ")
def row(name, code, err, maxlen=300):
    first = err.split("\n")[0]
    first = first if len(first)<maxlen else first[:maxlen]+" …"
    print(f"| {name} | {code} | `` {md(first)} `` |")
base=subprocess.run([B,"scenario"],capture_output=True,text=True).stdout
os.makedirs("v",exist_ok=True)
open("v/q.toml","w").write(base[:base.find("[[sites]]")]+'[[sites]]\nname = "A"\nx_m = 16000.0\ny_m = 20000.0\nz_m = 7400.0\n')
shutil.rmtree("v/out",ignore_errors=True)
subprocess.run([B,"plan","q.toml","--k","1","--out","out"],cwd="v",capture_output=True)
summary=open("v/out/summary.json").read()
os.makedirs("v/out/rrt",exist_ok=True)
H="start_s,duration_s,mu_rad_s,phi_rad\n"
TH="t_s,x_m,y_m,z_m,theta_rad,psi_rad,mu_rad_s,phi_rad,energy_wh,p_solar_w,p_motor_w,lit,clearance_m\n"
good=H+"0,120,0,0\n"
C=[("controls.csv: empty",summary,"",None),("controls.csv: wrong header",summary,"t,mu\n0,0\n",None),
("controls.csv: header only",summary,H,None),("controls.csv: a row with 3 fields",summary,H+"0,120,0\n",None),
("controls.csv: not a number",summary,H+"0,120,x,0\n",None),("controls.csv: NaN",summary,H+"0,NaN,0,0\n",None),
("controls.csv: infinity",summary,H+"0,120,inf,0\n",None),("controls.csv: gap in time",summary,H+"0,120,0,0\n100,120,0,0\n",None),
("controls.csv: zero duration",summary,H+"0,0,0,0\n",None),("controls.csv: a row longer than a day",summary,H+"0,90000,0,0\n",None),
("controls.csv: tour longer than 48 h",summary,H+"0,86400,0,0\n86400,86400,0,0\n172800,86400,0,0\n",None),
("controls.csv: control beyond its bounds (valid file)",summary,H+"0,120,0.5,0\n",None),
("trajectory.csv: a row with 3 fields",summary,good,TH+"0,1,2\n"),("trajectory.csv: wrong header",summary,good,"t_s\n0\n"),
("trajectory.csv: not the replay",summary,good,TH+"0,1,2,3,0,0,0,0,10,0,0,1,5\n"),
("summary.json: not JSON",'{',good,None),("summary.json: nested 100 000 deep","["*100000+"]"*100000,good,None),
("summary.json: no scenario",'{"algorithms": {}}',good,None),
("summary.json: scenario of the wrong type",summary.replace('"speed_m_s": 15.0','"speed_m_s": "fast"',1),good,None),
("summary.json: scenario value out of range",summary.replace('"speed_m_s": 15.0','"speed_m_s": 1e300',1),good,None),
]
print("| class | exit | message |\n|---|---|---|")
for name,s,c,t in C:
    open("v/out/summary.json","w").write(s)
    open("v/out/rrt/controls.csv","w").write(c)
    if os.path.exists("v/out/rrt/trajectory.csv"): os.remove("v/out/rrt/trajectory.csv")
    if t is not None: open("v/out/rrt/trajectory.csv","w").write(t)
    r=subprocess.run([B,"validate","out/rrt"],cwd="v",capture_output=True,text=True)
    err=(r.stderr.strip() or r.stdout.strip())
    row(name, r.returncode, err)
