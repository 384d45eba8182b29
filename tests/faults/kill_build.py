#!/usr/bin/python3
"""Kill test: `brainforest build` killed (SIGKILL) at random moments leaves no partial or corrupt file, and
the next complete run gives the same bytes as an uninterrupted one, at any thread count.

1. A reference run, uninterrupted, on one thread (BRAINFOREST_THREADS=1) into WORK/reference.
2. KILLS times into WORK/killed (one folder for all, as a user re-running `build` would): a run on the cores
   killed with SIGKILL at a moment drawn uniformly from [2 %, 98 %] of the reference's wall time; then every
   file under WORK/killed is checked by a reader independent of BrainForest's (json, gzip + the NIfTI-1 header's
   data size, the PLY header's counts against the body, GIFTI's XML and each DataArray's decoded size, the glb
   header and chunk lengths); hidden temporaries (".NAME.tmpPID", ".STAGE-partial") may be there, any other
   file must parse.  Then a complete run (at 8 threads every other time, else the cores) into the same folder.
3. After each complete run: the files (timings.json aside: wall times) are byte-identical to the reference's
   (in the JSON reports, the --out folder they name read as this run's), the same set, and no temporary is left.

usage: tests/faults/kill_build.py [--brainforest PATH] [--kills 10] [--seed 1] [--work DIR] [--reference DIR]
                                  [-- BUILD ARGS...]
Exit 0 when every check passes; otherwise the first failure is printed and the exit is 1.
"""
import argparse
import base64
import gzip
import json
import os
import random
import signal
import struct
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def is_temporary(name):
    return name.startswith(".") and (".tmp" in name[1:] or ".partial" in name or ".old" in name or
                                     name.endswith("-partial"))


def check_nifti(path):
    data = gzip.decompress(open(path, "rb").read()) if path.endswith(".gz") else open(path, "rb").read()
    if len(data) < 348:
        return "shorter than a NIfTI-1 header"
    for endian in "<>":
        if struct.unpack(endian + "i", data[:4])[0] == 348:
            break
    else:
        return "not a NIfTI-1 header"
    dim = struct.unpack(endian + "8h", data[40:56])
    bitpix = struct.unpack(endian + "h", data[72:74])[0]
    offset = int(struct.unpack(endian + "f", data[108:112])[0])
    count = 1
    for d in dim[1:1 + dim[0]]:
        count *= d
    if len(data) != offset + count * bitpix // 8:
        return "%d bytes, the header says %d" % (len(data), offset + count * bitpix // 8)
    return None


PLY_SIZES = {"char": 1, "uchar": 1, "int8": 1, "uint8": 1, "short": 2, "ushort": 2, "int16": 2, "uint16": 2,
             "int": 4, "uint": 4, "int32": 4, "uint32": 4, "float": 4, "float32": 4, "double": 8, "float64": 8}


def check_ply(path):
    data = open(path, "rb").read()
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply\n") or end < 0:
        return "no PLY header"
    header = data[:end].decode("ascii").splitlines()
    body = data[end + len(b"end_header\n"):]
    fmt = next(line.split()[1] for line in header if line.startswith("format"))
    elements = []
    for line in header:
        w = line.split()
        if w[0] == "element":
            elements.append([w[1], int(w[2]), []])
        elif w[0] == "property":
            elements[-1][2].append(w[1:])
    if fmt == "ascii":
        lines = body.decode("ascii").splitlines()
        want = sum(e[1] for e in elements)
        return None if len(lines) == want else "%d body lines, the header says %d" % (len(lines), want)
    at = 0
    e = "<" if fmt == "binary_little_endian" else ">"
    for name, count, props in elements:
        if all(p[0] != "list" for p in props):
            at += count * sum(PLY_SIZES[p[0]] for p in props)
            continue
        for _ in range(count):  # list properties: walk the records
            for p in props:
                if p[0] == "list":
                    n_size, item = PLY_SIZES[p[1]], PLY_SIZES[p[2]]
                    if at + n_size > len(body):
                        return "body ends inside element %s" % name
                    n = int.from_bytes(body[at:at + n_size], "little" if e == "<" else "big")
                    at += n_size + n * item
                else:
                    at += PLY_SIZES[p[0]]
    return None if at == len(body) else "body %d bytes, the header says %d" % (len(body), at)


GIFTI_SIZES = {"NIFTI_TYPE_FLOAT32": 4, "NIFTI_TYPE_INT32": 4, "NIFTI_TYPE_UINT8": 1, "NIFTI_TYPE_FLOAT64": 8}


def check_gifti(path):
    root = ET.parse(path).getroot()
    for da in root.iter("DataArray"):
        count = 1
        for i in range(int(da.get("Dimensionality"))):
            count *= int(da.get("Dim%d" % i))
        data = da.find("Data").text or ""
        enc = da.get("Encoding")
        if enc == "ASCII":
            got = len(data.split())
            size = count
        else:
            raw = base64.b64decode(data)
            if enc == "GZipBase64Binary":
                raw = zlib.decompress(raw)
            got, size = len(raw), count * GIFTI_SIZES[da.get("DataType")]
        if got != size:
            return "a DataArray holds %d, its dimensions say %d" % (got, size)
    return None


def check_glb(path):
    data = open(path, "rb").read()
    magic, version, length = struct.unpack("<4sII", data[:12])
    if magic != b"glTF" or version != 2 or length != len(data):
        return "glb header: %r v%d length %d, file %d" % (magic, version, length, len(data))
    at = 12
    while at < len(data):
        chunk, kind = struct.unpack("<I4s", data[at:at + 8])
        if kind == b"JSON":
            json.loads(data[at + 8:at + 8 + chunk])
        at += 8 + chunk
    return None if at == len(data) else "chunks overrun the file"


def check_file(path):
    """None if the file parses, else what is wrong."""
    try:
        if path.endswith(".json"):
            json.load(open(path))
            return None
        if path.endswith(".nii.gz") or path.endswith(".nii"):
            return check_nifti(path)
        if path.endswith(".ply"):
            return check_ply(path)
        if path.endswith(".gii"):
            return check_gifti(path)
        if path.endswith(".glb"):
            return check_glb(path)
        return "no reader for this kind of file"
    except Exception as e:  # a reader's failure is the finding
        return "%s: %s" % (type(e).__name__, e)


def walk(folder):
    """(relative path -> absolute path) of the visible files, and the temporaries."""
    files, temporaries = {}, []
    for dirpath, dirnames, filenames in os.walk(folder):
        for d in list(dirnames):
            if is_temporary(d):
                temporaries.append(os.path.join(dirpath, d))
                dirnames.remove(d)
        for f in filenames:
            p = os.path.join(dirpath, f)
            if is_temporary(f):
                temporaries.append(p)
            else:
                files[os.path.relpath(p, folder)] = p
    return files, temporaries


def build(cli, out, args, threads, kill_after=None):
    env = dict(os.environ)
    if threads:
        env["BRAINFOREST_THREADS"] = str(threads)
    else:
        env.pop("BRAINFOREST_THREADS", None)
    t0 = time.monotonic()
    p = subprocess.Popen([cli, "build", "--quiet", "--out", out] + args, env=env, stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, start_new_session=True)
    if kill_after is None:
        _, err = p.communicate()
        return p.returncode, time.monotonic() - t0, err.decode(errors="replace")
    try:
        p.wait(timeout=kill_after)
        return p.returncode, time.monotonic() - t0, "finished before the kill"
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        return p.returncode, time.monotonic() - t0, ""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--brainforest", default=os.path.join(ROOT, "build/native/native/brainforest"))
    ap.add_argument("--kills", type=int, default=10)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--work", default=os.path.join(ROOT, "build/kill_test"))
    ap.add_argument("--reference", default=None, help="an uninterrupted run's folder (else one is made)")
    ap.add_argument("build_args", nargs="*")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    os.makedirs(a.work, exist_ok=True)
    reference = a.reference or os.path.join(a.work, "reference")
    if a.reference is None:
        subprocess.run(["rm", "-rf", reference], check=True)
        code, seconds, err = build(a.brainforest, reference, a.build_args, threads=1)
        if code != 0:
            sys.exit("reference build failed (%d): %s" % (code, err.strip()[-400:]))
        print("reference run: %.1f s, one thread" % seconds, flush=True)
    else:
        seconds = json.load(open(os.path.join(reference, "timings.json"))).get("total_s", 300.0)
    ref_files, _ = walk(reference)
    ref_files.pop("timings.json", None)
    ref_bytes = {k: open(p, "rb").read() for k, p in ref_files.items()}
    killed = os.path.join(a.work, "killed")
    subprocess.run(["rm", "-rf", killed], check=True)

    def expected(rel):
        # The reports name the run's --out folder (report.json, segment.json): the reference's, read as this one's.
        if rel.endswith(".json"):
            return ref_bytes[rel].replace(reference.encode(), killed.encode())
        return ref_bytes[rel]
    print("%-4s %9s %7s %8s %6s %11s %9s %8s  %s" % ("kill", "at_s", "files", "corrupt", "temps", "complete_s",
                                                   "threads", "same", "problems"), flush=True)
    failures = 0
    for i in range(a.kills):
        at = rng.uniform(0.02, 0.98) * seconds
        code, _, note = build(a.brainforest, killed, a.build_args, threads=None, kill_after=at)
        files, temps = walk(killed)
        problems = []
        for rel, p in sorted(files.items()):
            why = check_file(p)
            if why:
                problems.append("%s: %s" % (rel, why))
        threads = 8 if i % 2 == 0 else None
        code, complete_s, err = build(a.brainforest, killed, a.build_args, threads=threads)
        if code != 0:
            problems.append("complete run failed (%d): %s" % (code, err.strip()[-200:]))
        after, left = walk(killed)
        after.pop("timings.json", None)
        if left:
            problems.append("temporaries left after the complete run: %s" % ", ".join(left[:3]))
        if set(after) != set(ref_files):
            problems.append("file set differs: only here %s, only in the reference %s" % (
                sorted(set(after) - set(ref_files))[:3], sorted(set(ref_files) - set(after))[:3]))
        differ = [k for k in sorted(set(after) & set(ref_files)) if open(after[k], "rb").read() != expected(k)]
        if differ:
            problems.append("bytes differ from the reference: %s" % ", ".join(differ[:5]))
        failures += bool(problems)
        corrupt = sum(1 for p in problems if p.split(":")[0] in files)
        print("%-4d %9.1f %7d %8d %6d %11.1f %9s %8s  %s" % (
            i + 1, at, len(files), corrupt, len(temps), complete_s, threads or "cores", "yes" if not differ else
            "no", "; ".join(problems) or "-"), flush=True)
    print("%d of %d kills: no partial file, and the next run equal to the uninterrupted one byte for byte (%d files)"
          % (a.kills - failures, a.kills, len(ref_files)))
    print("# pass %d\n# fail %d" % (a.kills - failures, failures))  # the counts tools/test.sh reads
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
