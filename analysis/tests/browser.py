"""Renders a report in headless Debian chromium and reports which images failed and what the console said.

A probe copy of index.html (beside the original, so relative figure paths resolve the same) records every
<img> that did not load (naturalWidth == 0) and every window error event into a <pre id="probe-result"> that
--dump-dom prints. It also carries one deliberately missing image, so each run proves the probe can see a failure.
Console messages come from chromium's log (--enable-logging=stderr), where they appear as ":CONSOLE" lines.
"""

import json
import os
import pathlib
import re
import subprocess
import tempfile

CHROMIUM = pathlib.Path(os.environ.get("VFE_CHROMIUM", "/usr/bin/chromium"))
MISSING_CONTROL = "__probe_control_missing__.png"

_HEAD = ("<script>window.__probeErrors=[];window.addEventListener('error',function(e){"
         "window.__probeErrors.push(String(e.message||e.type)+' '+((e.target&&e.target.src)||''));},true);"
         "</script>")
_TAIL = ("<img id=\"probe-control\" src=\"" + MISSING_CONTROL + "\" alt=\"control\">"
         "<script>window.addEventListener('load',function(){var bad=[];var n=0;"
         "for(var i=0;i<document.images.length;i++){var im=document.images[i];"
         "if(im.id==='probe-control')continue;n++;"
         "if(!im.complete||im.naturalWidth===0)bad.push(im.getAttribute('src'));}"
         "var c=document.getElementById('probe-control');"
         "var d=document.createElement('pre');d.id='probe-result';"
         "var conc=document.getElementById('conclusion');var r=conc?conc.getBoundingClientRect():null;"
         "var wide=[];var t=document.querySelectorAll('table');for(var j=0;j<t.length;j++){"
         "var box=t[j].parentElement;if(t[j].scrollWidth>box.clientWidth+1)wide.push(t[j].className);}"
         "var layout={inner_width:window.innerWidth,inner_height:window.innerHeight,"
         "scroll_width:document.documentElement.scrollWidth,client_width:document.documentElement.clientWidth,"
         "conclusion_top:r?r.top+window.scrollY:null,conclusion_bottom:r?r.bottom+window.scrollY:null,"
         "tables_wider_than_their_box:wide};"
         "d.textContent=JSON.stringify({images:n,failed:bad,control_failed:c.naturalWidth===0,"
         "errors:window.__probeErrors,layout:layout});document.body.appendChild(d);});</script>")


def available():
    return CHROMIUM.is_file() and os.access(CHROMIUM, os.X_OK)


# The screen a navigation engineer opens the report on (issue 13): 1400 x 900 CSS pixels.
WINDOW = (1400, 900)


def render(index_html, timeout_s=120):
    """Returns (probe dict, console lines) for the report page index_html, laid out in a WINDOW-sized viewport.
    The probe's `layout` holds the viewport, the document's scroll width, the conclusion block's page offsets and
    the tables wider than their container."""
    index_html = pathlib.Path(index_html)
    page = index_html.read_text(encoding="utf-8")
    assert "<head>" in page and "</body>" in page
    probe = index_html.with_name("probe_" + index_html.name)
    probe.write_text(page.replace("<head>", "<head>" + _HEAD, 1).replace("</body>", _TAIL + "</body>", 1),
                     encoding="utf-8")
    try:
        with tempfile.TemporaryDirectory() as profile:
            run = subprocess.run(
                [str(CHROMIUM), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 f"--user-data-dir={profile}", "--enable-logging=stderr", "--v=0", "--virtual-time-budget=5000",
                 f"--window-size={WINDOW[0]},{WINDOW[1]}", "--hide-scrollbars", "--dump-dom",
                 probe.resolve().as_uri()],
                capture_output=True, text=True, timeout=timeout_s)
    finally:
        probe.unlink()
    match = re.search(r'<pre id="probe-result">(.*?)</pre>', run.stdout, re.S)
    assert match, f"chromium printed no probe result (exit {run.returncode}); stderr:\n{run.stderr[-2000:]}"
    result = json.loads(match.group(1).replace("&quot;", '"').replace("&amp;", "&").replace("&lt;", "<")
                        .replace("&gt;", ">"))
    console = [line for line in run.stderr.splitlines() if ":CONSOLE" in line]
    return result, console


def assert_renders_cleanly(index_html, expected_images):
    result, console = render(index_html)
    assert result["control_failed"], "the probe did not detect its deliberately missing image"
    errors = [e for e in result["errors"] if MISSING_CONTROL not in e]
    assert result["images"] == expected_images, result
    assert result["failed"] == [], result
    assert errors == [], errors
    assert console == [], console
