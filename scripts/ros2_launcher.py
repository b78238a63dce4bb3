#!/usr/bin/env python3
"""A small stand-in for ros2cli's ``ros2`` where no ROS 2 install provides one.

Installed by ``scripts/setup.sh`` as ``.venv/bin/ros2`` only when no real ``ros2`` is
on PATH. It implements just::

    ros2 run [--prefix CMD] PKG EXE [ARGS...]
    ros2 pkg executables [--full-path] [PKG]
    ros2 pkg prefix [--share] PKG
    ros2 pkg list

and resolves packages the way ros2cli does (ament_index_python): the first prefix in
``AMENT_PREFIX_PATH`` that holds ``share/ament_index/resource_index/packages/PKG`` is
the package's prefix, and its executables are the executable files under
``<prefix>/lib/PKG/``. If ``AMENT_PREFIX_PATH`` is unset, this interpreter's
prefix (the virtual environment) is used. Unlike ros2cli, ``run`` replaces itself
with the executable (exec) instead of running it as a child, so that a signal sent
to the ``ros2 run`` process (SIGINT, SIGTERM, SIGKILL) reaches the node itself.
Only the standard library is used.
"""
import argparse
import os
import shlex
import sys

RESOURCE_DIR = os.path.join('share', 'ament_index', 'resource_index', 'packages')


def prefixes():
    value = os.environ.get('AMENT_PREFIX_PATH')
    if value is None:
        return [sys.prefix]
    return [p for p in value.split(os.pathsep) if p]


def package_prefix(pkg):
    for prefix in prefixes():
        if os.path.isfile(os.path.join(prefix, RESOURCE_DIR, pkg)):
            return prefix
    return None


def all_packages():
    found = {}
    for prefix in prefixes():
        d = os.path.join(prefix, RESOURCE_DIR)
        if os.path.isdir(d):
            for name in os.listdir(d):
                if not name.startswith('.') and os.path.isfile(os.path.join(d, name)):
                    found.setdefault(name, prefix)
    return found


def executable_paths(prefix, pkg):
    base = os.path.join(prefix, 'lib', pkg)
    out = []
    for dirpath, dirnames, filenames in os.walk(base):
        dirnames[:] = [d for d in dirnames if not d.startswith('.')]
        for f in filenames:
            path = os.path.join(dirpath, f)
            if os.access(path, os.X_OK):
                out.append(path)
    return sorted(out)


def fail(msg, code=1):
    print(msg, file=sys.stderr)
    return code


def _need_prefix(pkg):
    prefix = package_prefix(pkg)
    if prefix is None:
        where = os.environ.get('AMENT_PREFIX_PATH', sys.prefix + ' (AMENT_PREFIX_PATH unset)')
        raise SystemExit(fail(f'Package not found: {pkg!r} (searched AMENT_PREFIX_PATH={where}). '
                              f'Run `make setup` and `. .venv/bin/activate`.'))
    return prefix


def cmd_run(args):
    prefix = _need_prefix(args.package_name)
    matches = [p for p in executable_paths(prefix, args.package_name)
               if os.path.basename(p) == args.executable_name]
    if not matches:
        return fail(f'No executable found: {args.executable_name!r} in package '
                    f'{args.package_name!r} (try `ros2 pkg executables {args.package_name}`)')
    if len(matches) > 1:
        return fail('Multiple executables found:\n' + '\n'.join('- ' + m for m in matches))
    cmd = [matches[0]] + list(args.argv)
    if args.prefix:
        cmd = shlex.split(args.prefix) + cmd
    sys.stdout.flush()
    sys.stderr.flush()
    try:
        os.execvp(cmd[0], cmd)
    except OSError as e:
        return fail(f'Could not run {cmd[0]}: {e}')


def cmd_pkg(args):
    if args.pkg_cmd == 'prefix':
        prefix = _need_prefix(args.package_name)
        print(os.path.join(prefix, 'share', args.package_name) if args.share else prefix)
        return 0
    if args.pkg_cmd == 'list':
        for name in sorted(all_packages()):
            print(name)
        return 0
    if args.pkg_cmd == 'executables':
        if args.package_name:
            pkgs = {args.package_name: _need_prefix(args.package_name)}
        else:
            pkgs = all_packages()
        for pkg in sorted(pkgs):
            for path in executable_paths(pkgs[pkg], pkg):
                print(path if args.full_path else f'{pkg} {os.path.basename(path)}')
        return 0
    return fail('ros2 pkg: choose a sub-command (executables, prefix, list); see --help')


def build_parser():
    p = argparse.ArgumentParser(
        prog='ros2',
        description='Minimal ros2 launcher installed by upfc_ros where ros2cli is absent: '
                    'run and pkg, resolving through the ament index in AMENT_PREFIX_PATH.')
    sub = p.add_subparsers(dest='command', metavar='COMMAND')
    r = sub.add_parser('run', help='run an executable of a package')
    r.add_argument('--prefix', help='prefix command, e.g. "gdb -ex run --args"')
    r.add_argument('package_name')
    r.add_argument('executable_name')
    r.add_argument('argv', nargs=argparse.REMAINDER, help='arguments passed to the executable')
    k = sub.add_parser('pkg', help='information about packages')
    ksub = k.add_subparsers(dest='pkg_cmd', metavar='SUBCOMMAND')
    e = ksub.add_parser('executables', help='list the executables of a package (or of all)')
    e.add_argument('--full-path', action='store_true', help='print full paths')
    e.add_argument('package_name', nargs='?')
    x = ksub.add_parser('prefix', help='print the prefix of a package')
    x.add_argument('--share', action='store_true', help='print the share directory instead')
    x.add_argument('package_name')
    ksub.add_parser('list', help='list the packages in the ament index')
    return p


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    parser = build_parser()
    # `ros2 run PKG EXE --help` must reach EXE, so split off its arguments first.
    if len(argv) >= 1 and argv[0] == 'run':
        rest = argv[1:]
        head = []
        while rest and rest[0].startswith('-') and rest[0] not in ('-h', '--help'):
            head.append(rest.pop(0))
            if head[-1] == '--prefix' and rest:
                head.append(rest.pop(0))
        if len(rest) >= 2:
            args = parser.parse_args(['run'] + head + rest[:2])
            args.argv = rest[2:]
            return cmd_run(args)
    args = parser.parse_args(argv)
    if args.command == 'run':
        return cmd_run(args)
    if args.command == 'pkg':
        return cmd_pkg(args)
    parser.print_help()
    return 0 if not argv else 2


if __name__ == '__main__':
    try:
        sys.exit(main())
    except BrokenPipeError:          # e.g. `ros2 pkg executables | head`
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(1)
