#!/usr/bin/env python3
"""Checks that the core and io, and a program built on them, link nothing of GL, EGL, X11,
GLFW, epoxy or Dear ImGui: read from CMake's link interface of the libraries, the program's
link line (static libraries included) and what the dynamic loader resolves for it (ldd).

Usage: check_links.py INTERFACE_FILE LINK_TXT PROGRAM
       check_links.py --self-test
"""
import re
import subprocess
import sys

# A library of the display stack, by file or target name.
FORBIDDEN = re.compile(
    r"(lib(GL|GLX|GLU|OpenGL|EGL|GLES\w*|X11|xcb|glfw|epoxy|imgui)\b"
    r"|PkgConfig::(EPOXY|EGL|GLFW|IMGUI)\b|OpenGL::|\bglfw\b|-l(GL|EGL|X11|glfw|epoxy|imgui)\b)",
    re.IGNORECASE)


def offending(text: str) -> list:
    found = set()
    for token in re.split(r"[\s;]+", text):
        if FORBIDDEN.search(token):
            found.add(token)
    return sorted(found)


def check(interface: str, link_line: str, ldd: str) -> list:
    problems = []
    for what, text in (("CMake's link interface", interface), ("the link line", link_line),
                       ("ldd", ldd)):
        for token in offending(text):
            problems.append(f"{what}: {token}")
    return problems


def self_test() -> int:
    bad = [("core: PkgConfig::EPOXY", "", ""),
           ("", "g++ x.o libbuoy_core.a /usr/lib/x86_64-linux-gnu/libimgui.a", ""),
           ("", "", "\tlibEGL.so.1 => /lib/x86_64-linux-gnu/libEGL.so.1 (0x1)"),
           ("", "", "\tlibglfw.so.3 => /lib/x86_64-linux-gnu/libglfw.so.3 (0x1)")]
    good = ("core: OpenMP::OpenMP_CXX;glm::glm;PkgConfig::HWY", "g++ x.o libbuoy_core.a -lgomp",
            "\tlibgomp.so.1 => /lib/x86_64-linux-gnu/libgomp.so.1 (0x1)")
    failed = sum(1 for case in bad if not check(*case))
    failed += 1 if check(*good) else 0
    print(f"{len(bad) + 1 - failed} passed, {failed} failed")
    return 1 if failed else 0


def main() -> int:
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    if len(sys.argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    interface_file, link_txt, program = sys.argv[1:]
    with open(interface_file) as f:
        interface = f.read()
    with open(link_txt) as f:
        link_line = f.read()
    ldd = subprocess.run(["ldd", program], capture_output=True, text=True, check=True).stdout
    # GCC's OpenMP runtime, or LLVM's in the clang (sanitizer and fuzz) tree.
    if not re.search(r"lib(g|)omp\.so", ldd) or "buoy_core" not in link_line:
        print(f"{program}: not the program expected (no OpenMP runtime, or not linked with "
              f"buoy_core): nothing was checked")
        return 1
    problems = check(interface, link_line, ldd)
    for p in problems:
        print(f"{program}: links {p}")
    if not problems:
        print(f"links: buoy_core, buoy_io and {program} link no GL, EGL, X11, GLFW, epoxy or ImGui")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
