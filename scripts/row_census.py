#!/usr/bin/env python3
"""Rows of a `taylorc decompose` listing that a step computes, by operation.

Usage: taylorc decompose MODEL | scripts/row_census.py [--branches 0=9,1=9,2=9,3=1,4=0]
A step computes the rows the derivatives, events and switching functions
need (the output-only rows are skipped), and of the branch-guarded rows only
those of the active branches (--branches: piecewise=branch; default: every
guarded row counted as inactive). Prints the count per operation class and
the cost per order k in multiply-adds (convolutions: k + 1 terms, etc.);
--order K: the exact sum terms of runtime/kernel/recurrences.hpp per order
0..K and kind, and their total over a jet of order K.
"""
import re, sys, argparse, collections

ap = argparse.ArgumentParser()
ap.add_argument("--branches", default="")
ap.add_argument("--order", type=int, default=0,
                help="also print the exact sum terms (multiply-adds) per order 0..ORDER and kind")
a = ap.parse_args()
active = {int(p): int(b) for p, b in (x.split("=") for x in a.branches.split(",") if x)}

lines = sys.stdin.read().splitlines()
states = [m.group(1) for m in (re.match(r"(\w+)' = ", l) for l in lines) if m]
OPERAND = r"\bu\d+\b|\b(?:%s)\b" % "|".join(map(re.escape, states))
rows, roots = {}, []
for line in lines:
    m = re.match(r"u(\d+) = (.*?)(?:    \[only in branch (\d+) of piecewise#(\d+)\])?$", line.rstrip("\n"))
    if m:
        rows[int(m.group(1))] = (m.group(2), (int(m.group(4)), int(m.group(3))) if m.group(3) else None)
        continue
    m = re.match(r"(?:\S+' = |event \S+ = |piecewise#\d+ switches on |table#\d+ switches on )u(\d+)", line)
    if m:
        roots.append(int(m.group(1)))


def classify(text):
    if text.startswith("piecewise#"): return "select"
    if text.endswith(" constant]"): return "linear"  # a product with a row constant over the step
    for f, c in (("sin(", "sin/cos"), ("cos(", "sin/cos"), ("sinh(", "sin/cos"), ("cosh(", "sin/cos"),
                 ("exp(", "exp/log"), ("log(", "exp/log"), ("sqrt(", "sqrt"), ("atan2(", "atan2"),
                 ("acos(", "inverse trig"), ("asin(", "inverse trig"), ("atan(", "inverse trig"),
                 ("wrap(", "linear")):
        if text.startswith(f): return c
    if re.search(r"\^2$", text): return "square"
    if "^" in text: return "pow"
    if " * " in text and len(re.findall(OPERAND, text)) == 2: return "product"
    if " / " in text:
        ops = re.findall(OPERAND, text.split(" / ")[1])
        return "division" if ops else "linear"
    return "linear"

# Reachability from the step roots.
need = set()
stack = list(roots)
while stack:
    v = stack.pop()
    if v in need or v not in rows: continue
    need.add(v)
    for u in re.findall(r"\bu(\d+)\b", rows[v][0]):
        stack.append(int(u))
    # pairs: sin/cos computed together
    t = rows[v][0]
    if t.startswith(("sin(", "cos(", "sinh(", "cosh(")):
        for w in (v - 1, v + 1):
            if w in rows and rows[w][0].partition("(")[2] == t.partition("(")[2]: need.add(w)

count = collections.Counter()
for v in sorted(need):
    text, guard = rows[v]
    if guard and active.get(guard[0]) != guard[1]: continue
    count[classify(text)] += 1
cost = {"product": 1, "division": 1, "square": 0.5, "sqrt": 0.5, "exp/log": 1, "sin/cos": 1, "pow": 2,
        "atan2": 3, "inverse trig": 1, "linear": 0, "select": 0}
print("rows in the listing: %d, step rows: %d, active in this step: %d" % (len(rows), len(need), sum(count.values())))
for k in sorted(count, key=lambda c: -count[c]):
    print("  %-13s %4d" % (k, count[k]))
print("multiply-adds per order k: %.1f k + %d (rows)" % (sum(cost[c] * n for c, n in count.items()), sum(count.values())))


def terms(kind, k):
    """Sum terms (multiply-adds) of one row of `kind` at order k >= 1 (recurrences.hpp)."""
    half = (k + 1) // 2 + (1 if k % 2 == 0 else 0)
    return {"product": k + 1, "division": k, "square": half, "sqrt": half - 1, "exp/log": k - 0.5,
            "sin/cos": k, "pow": k, "atan2": 3 * k - 1, "inverse trig": k - 1}.get(kind, 0)


if a.order:
    kinds = [c for c in sorted(count, key=lambda c: -count[c]) if terms(c, 4)]
    print("sum terms per order (rows x terms; exp/log: the mean of exp k and log k - 1; sin/cos per row):")
    print("  k " + "".join("%13s" % c for c in kinds) + "        total")
    total = 0
    for k in range(1, a.order + 1):
        row = [count[c] * terms(c, k) for c in kinds]
        total += sum(row)
        print("%3d " % k + "".join("%13g" % x for x in row) + "%13g" % sum(row))
    print("jet of order %d: %g sum terms at orders 1..%d, plus %d rows x %d orders" %
          (a.order, total, a.order, sum(count.values()), a.order + 1))
