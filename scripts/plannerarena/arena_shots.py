#!/usr/bin/python3
"""Drive OMPL's Planner Arena (a running Shiny app) in headless Chromium over
the DevTools protocol and save PNG screenshots of its tabs.

usage: arena_shots.py --app URL --devtools PORT --db FILE --out DIR
                      [--load upload|url] [--perf-attrs a,b|c] [--prog-attrs a,b]

--load upload (default) loads DB through the "Change database" upload widget,
as a user would.  --load url opens URL as given (it must already carry
?user=U&job=J, which makes the app read /tmp/omplweb_sessions/U/J).

Besides the PNGs it writes DIR/attributes.txt: the attribute names the app
lists (value and displayed label), the planners and the problem parameters.
Uses only the Python standard library and python3-websocket (Debian).
"""
import argparse
import base64
import json
import os
import sys
import time
import urllib.request

import websocket  # Debian: python3-websocket


class Page:
    def __init__(self, devtools_port):
        deadline = time.time() + 30
        while True:
            try:
                with urllib.request.urlopen(
                        "http://127.0.0.1:%d/json/list" % devtools_port,
                        timeout=5) as r:
                    targets = json.load(r)
                pages = [t for t in targets if t.get("type") == "page"]
                if pages:
                    break
            except OSError:
                pass
            if time.time() > deadline:
                sys.exit("arena_shots: no Chromium page on DevTools port %d"
                         % devtools_port)
            time.sleep(0.5)
        self.ws = websocket.create_connection(
            pages[0]["webSocketDebuggerUrl"], timeout=120,
            suppress_origin=True)
        self.next_id = 0

    def call(self, method, **params):
        self.next_id += 1
        my_id = self.next_id
        self.ws.send(json.dumps({"id": my_id, "method": method,
                                 "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == my_id:
                if "error" in msg:
                    raise RuntimeError("%s: %s" % (method, msg["error"]))
                return msg.get("result", {})

    def js(self, expression):
        res = self.call("Runtime.evaluate", expression=expression,
                        returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in res:
            raise RuntimeError("JS error in %r: %s"
                               % (expression[:80], res["exceptionDetails"]))
        return res["result"].get("value")

    def wait_for(self, expression, what, timeout=90):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if self.js(expression):
                return
            time.sleep(0.25)
        raise RuntimeError("timed out waiting for " + what)

    def settle(self, quiet=1.5, timeout=120):
        """Wait until Shiny has been idle (no busy flag, nothing
        recalculating) for `quiet` seconds."""
        busy = ("document.documentElement.classList.contains('shiny-busy')"
                " || document.querySelector('.recalculating') !== null"
                " || (window.Shiny && Shiny.shinyapp && "
                "     Shiny.shinyapp.$socket === null)")
        deadline = time.time() + timeout
        idle_since = None
        while time.time() < deadline:
            if self.js(busy):
                idle_since = None
            elif idle_since is None:
                idle_since = time.time()
            elif time.time() - idle_since >= quiet:
                return
            time.sleep(0.2)
        raise RuntimeError("Shiny did not become idle")

    def screenshot(self, path):
        # capture the whole page, not just the 1400x1000 viewport
        h = self.js("Math.max(document.body.scrollHeight,"
                    " document.documentElement.scrollHeight)")
        # at the window's width, as a user sees it (Database info has lines,
        # such as cpuinfo's Flags, that run thousands of pixels to the right)
        w = self.js("document.documentElement.clientWidth")
        shot = self.call("Page.captureScreenshot", format="png",
                         captureBeyondViewport=True,
                         clip={"x": 0, "y": 0, "width": w, "height": h,
                               "scale": 1})
        with open(path, "wb") as f:
            f.write(base64.b64decode(shot["data"]))
        print("arena_shots: wrote %s (%dx%d)" % (path, w, h))


def select_tab(page, value):
    page.js("$('a[data-value=\"%s\"]').tab('show'); true" % value)
    page.wait_for("$('a[data-value=\"%s\"]').parent().hasClass('active')"
                  % value, "tab " + value)


def set_select(page, input_id, value):
    """Set a Shiny selectInput (selectize) by its option value."""
    page.wait_for("(function(){var e=document.getElementById('%s');"
                  "return !!(e && e.selectize);})()" % input_id,
                  "select #" + input_id)
    ok = page.js("(function(){var s=document.getElementById('%s').selectize;"
                 "if(!(%s in s.options)) return false;"
                 "s.setValue(%s); return true;})()"
                 % (input_id, json.dumps(value), json.dumps(value)))
    if not ok:
        raise RuntimeError("#%s has no option %r" % (input_id, value))


def select_options(page, input_id):
    return page.js("(function(){var s=document.getElementById('%s').selectize;"
                   "return Object.values(s.options).sort(function(a,b){"
                   "return a.$order-b.$order;}).map(function(o){"
                   "return [o.value,o.label];});})()" % input_id)


def check_all(page, name):
    page.js("$('input[name=\"%s\"]').prop('checked', true).trigger('change');"
            " true" % name)


def checkbox_labels(page, name):
    return page.js("$('input[name=\"%s\"]').map(function(){return"
                   " [[this.value, $(this).parent().text().trim(),"
                   " this.checked]];}).get()" % name)


def pick(entry, values):
    """The first of the |-separated names in entry that is in values."""
    for name in entry.split("|"):
        if name in values:
            return name
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--app", required=True)
    ap.add_argument("--devtools", type=int, required=True)
    ap.add_argument("--db", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--load", choices=("upload", "url"), default="upload")
    # each entry may list alternatives, a|b: the first the database has is
    # plotted (the names with units are those the C++ side is moving to)
    ap.add_argument("--perf-attrs",
                    default="solution_length,path_length_m,"
                            "arrival_time_s|arrival_time,"
                            "min_clearance_m|min_clearance,"
                            "true_min_clearance_m|true_min_clearance,status")
    ap.add_argument("--prog-attrs", default="best_cost,iterations")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    out = lambda name: os.path.join(a.out, name)
    notes = []

    page = Page(a.devtools)
    page.call("Page.enable")
    page.call("Runtime.enable")
    page.call("DOM.enable")
    # the app's footer loads Google Analytics; there is no network here
    page.call("Network.enable")
    page.call("Network.setBlockedURLs", urls=["*google-analytics.com*"])
    page.call("Emulation.setDeviceMetricsOverride", width=1400, height=1000,
              deviceScaleFactor=1, mobile=False)
    page.call("Page.navigate", url=a.app)
    page.wait_for("!!(window.Shiny && Shiny.shinyapp &&"
                  " Shiny.shinyapp.isConnected())", "Shiny to connect")
    page.settle()

    if a.load == "upload":
        # the app opens on "Change database" when it has no default database
        select_tab(page, "database")
        page.settle()
        page.screenshot(out("00_change_database.png"))
        doc = page.call("DOM.getDocument", depth=-1)
        node = page.call("DOM.querySelector", nodeId=doc["root"]["nodeId"],
                         selector="#database")
        page.call("DOM.setFileInputFiles", nodeId=node["nodeId"],
                  files=[os.path.abspath(a.db)])
        page.wait_for("$('#database_progress .progress-bar').text()"
                      ".indexOf('complete') >= 0", "upload to complete")
    # after loading a database the server switches to "Overall performance"
    page.wait_for("$('a[data-value=\"performance\"]').parent()"
                  ".hasClass('active')", "the performance tab")
    page.wait_for("!!document.querySelector('#perf_plot img')",
                  "the performance plot", timeout=180)
    page.settle()

    # --- Overall performance --------------------------------------------
    attrs = select_options(page, "perf_attr")
    planners = checkbox_labels(page, "perf_planners")
    params = page.js("$('#perf_problem_param_select select').map(function(){"
                     "return [[this.id.replace(/^perfproblem_param/,''),"
                     " $(this).parent().parent().find('label').text().trim(),"
                     " $(this).val()]];}).get()")
    notes.append("performance attributes (value | label):")
    notes += ["  %s | %s" % tuple(x) for x in attrs]
    notes.append("planners (value | label | checked by default):")
    notes += ["  %s | %s | %s" % tuple(x) for x in planners]
    notes.append("problem parameters (name | label | value):")
    notes += ["  %s | %s | %s" % tuple(x) for x in (params or [])]
    page.screenshot(out("01_perf_time_default_planners.png"))

    check_all(page, "perf_planners")
    page.settle()
    page.screenshot(out("02_perf_time_all_planners.png"))

    values = [v for v, _ in attrs]
    n = 3
    for entry in [x for x in a.perf_attrs.split(",") if x]:
        attr = pick(entry, values)
        if attr is None:
            print("arena_shots: no performance attribute %r; skipped" % entry)
            notes.append("MISSING performance attribute: " + entry)
            continue
        set_select(page, "perf_attr", attr)
        page.settle()
        page.screenshot(out("%02d_perf_%s.png" % (n, attr)))
        n += 1

    # --- Progress ---------------------------------------------------------
    select_tab(page, "progress")
    page.settle()
    if page.js("!!document.getElementById('progress')"):
        page.wait_for("!!document.querySelector('#prog_plot img')",
                      "the progress plot", timeout=180)
        page.settle()
        prog = select_options(page, "progress")
        notes.append("progress attributes (value | label):")
        notes += ["  %s | %s" % tuple(x) for x in prog]
        notes.append("progress planners (value | label | checked):")
        notes += ["  %s | %s | %s" % tuple(x)
                  for x in checkbox_labels(page, "prog_planners")]
        pvalues = [v for v, _ in prog]
        first = True
        for entry in [x for x in a.prog_attrs.split(",") if x]:
            attr = pick(entry, pvalues)
            if attr is None:
                print("arena_shots: no progress attribute %r; skipped" % entry)
                notes.append("MISSING progress attribute: " + entry)
                continue
            if not first:
                set_select(page, "progress", attr)
                page.settle()
            first = False
            page.screenshot(out("%02d_progress_%s.png" % (n, attr)))
            n += 1
        # individual measurements on top of the smoothed curve
        page.js("$('#prog_show_adv_options').prop('checked', true)"
                ".trigger('change'); $('#progress_show_measurements')"
                ".prop('checked', true).trigger('change'); true")
        page.settle()
        page.screenshot(out("%02d_progress_%s_measurements.png"
                            % (n, pvalues and page.js("$('#progress').val()"))))
        n += 1
    else:
        notes.append("progress tab: no progress attribute widget (%s)"
                     % page.js("$('#progress_page').text().trim()"))
        page.screenshot(out("%02d_progress.png" % n))
        n += 1

    # --- Regression (one version only: the app says so) -------------------
    select_tab(page, "regression")
    page.settle()
    page.screenshot(out("%02d_regression.png" % n))
    n += 1

    # --- Database info: two sub-tabs --------------------------------------
    select_tab(page, "dbinfo")
    page.settle()
    page.screenshot(out("%02d_dbinfo_benchmark_setup.png" % n))
    n += 1
    page.js("$('#dbinfo_page a[data-value=\"Planner Configurations\"]')"
            ".tab('show'); true")
    page.settle()
    page.screenshot(out("%02d_dbinfo_planner_configurations.png" % n))

    with open(out("attributes.txt"), "w") as f:
        f.write("\n".join(notes) + "\n")
    print("arena_shots: wrote " + out("attributes.txt"))


if __name__ == "__main__":
    main()
