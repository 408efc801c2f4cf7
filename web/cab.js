// railload_ros cab display: polls /state.json every 0.1 s and shows it.
// Freshness is judged here, by this page's own clock: the age the node relays for the
// lift_off heartbeat plus the time since that answer came.  Older than stale_after, or
// no answer for that long (the node or the network gone): NO DATA, and every figure is
// blanked: the page never keeps showing an old "SAFE".
"use strict";

const POLL_MS = 100;
const RENDER_MS = 50;
const DEFAULT_STALE = 0.25;
let latest = null;       // the last answer
let receivedAt = -Infinity;   // performance.now() when it came [ms]
let inFlight = false;

const $ = (id) => document.getElementById(id);
const dash = "\u2013";

function kN(newton) { return newton === null ? dash : (newton / 1000).toFixed(1) + " kN"; }
function kg(mass) { return mass === null || mass === undefined ? dash : Math.round(mass) + " kg"; }
function percent(share) { return share === null ? dash : Math.round(100 * share) + " %"; }

async function poll() {
  if (inFlight) return;
  inFlight = true;
  const abort = new AbortController();
  const timer = setTimeout(() => abort.abort(), 1000);
  try {
    const answer = await fetch("state.json", { cache: "no-store", signal: abort.signal });
    if (answer.ok) {
      latest = await answer.json();
      receivedAt = performance.now();
    }
  } catch (error) {
    // no answer: the age grows by this page's clock until it shows NO DATA
  } finally {
    clearTimeout(timer);
    inFlight = false;
  }
  render();
}

function sinceAnswer() { return (performance.now() - receivedAt) / 1000; }

function fresh(part, staleAfter) {
  return part !== null && part !== undefined && part.age + sinceAnswer() <= staleAfter;
}

function setClass(element, name) { element.className = name; }

function render() {
  const staleAfter = latest ? latest.stale_after : DEFAULT_STALE;
  const live = latest !== null && sinceAnswer() <= staleAfter &&
    fresh(latest.lift_off, staleAfter);
  if (!live && document.body.dataset.freshness !== "nodata") {
    // when this page turned to NO DATA, by its clock [ms since the epoch]
    document.body.dataset.nodataSince = String(Date.now());
  }
  document.body.dataset.freshness = live ? "live" : "nodata";
  const banner = $("banner");
  if (!live) {
    setClass(banner, "nodata");
    $("alarm").textContent = "NO DATA";
    $("alarm-detail").textContent = latest === null ? "waiting for the suite" :
      "nothing from the suite for " + Math.min(99.9, latest.lift_off === null ? 99.9 :
        latest.lift_off.age + sinceAnswer()).toFixed(1) + " s: treat as NOT SAFE";
    setClass($("permit"), "nodata");
    $("permit").textContent = "MOTION: NO DATA";
    showSample(null, null);
    showWeighing(null);
    $("age").textContent = dash;
    return;
  }
  const sample = fresh(latest.sample, staleAfter) ? latest.sample : null;
  // Raised if the heartbeat says so or the sample shown does (or does not know): SAFE
  // only when both say clear.
  const raised = latest.lift_off.raised || (sample !== null && sample.lift_off !== false);
  if (raised) {
    setClass(banner, "alarm");
    $("alarm").textContent = "LIFT-OFF ALARM";
    $("alarm-detail").textContent = sample === null ? "load unknown" :
      sample.reason.replace("_", " ") + (sample.wheel_at_risk ? " \u00b7 wheel " +
        sample.wheel_at_risk + " " + kN(sample.min_q) : "");
  } else {
    setClass(banner, "safe");
    $("alarm").textContent = "SAFE";
    $("alarm-detail").textContent = sample === null ? "" : "every wheel above " +
      kN(latest.limits.min_wheel_load);
  }
  const permit = $("permit");
  const permitFresh = fresh(latest.permit, staleAfter);
  if (permitFresh && latest.permit.permitted && !raised) {
    setClass(permit, "permitted");
    permit.textContent = "MOTION PERMITTED";
  } else {
    // never "permitted" beside an alarm: the permit follows it a few ms later
    setClass(permit, "stopped");
    permit.textContent = !permitFresh ? "STOP MOTION (no permit signal)" :
      latest.permit.permitted ? "STOP MOTION" : "MOTION STOPPED";
  }
  showSample(sample, latest.limits);
  showWeighing(latest);
  $("age").textContent = "lift_off " + Math.round(1000 * (latest.lift_off.age +
    sinceAnswer())) + " ms old";
}

function showSample(sample, limits) {
  const top = limits ? 2 * limits.nominal_wheel_load : 1;
  for (const wheel of ["A", "B", "C", "D"]) {
    const box = $("wheel-" + wheel);
    const data = sample ? sample.wheels[wheel] : null;
    const q = data ? data.q : null;
    const u = data ? data.utilisation : null;
    const bar = box.querySelector(".bar");
    box.querySelector(".q").textContent = kN(q);
    box.querySelector(".q").className = "q " + (u === null ? "" : u >= 1 ? "alarm" :
      u >= limits.warn_utilisation ? "warn" : "");
    box.querySelector(".q").dataset.value = q === null ? "" : String(q);
    box.querySelector(".u").textContent = u === null ? dash : percent(u) + " used";
    bar.style.height = q === null ? "0" : Math.max(0, Math.min(100, 100 * q / top)) + "%";
    bar.className = "bar " + (u === null ? "unknown" : u >= 1 ? "alarm" :
      u >= limits.warn_utilisation ? "warn" : "safe");
    // the wheel at risk framed while the alarm is raised: where to look
    box.className = "wheel" + (sample && sample.lift_off !== false &&
      sample.wheel_at_risk === wheel ? " at-risk" : "");
    box.querySelector(".limit").style.bottom = limits ?
      (100 * limits.min_wheel_load / top) + "%" : "0";
  }
  const util = $("utilisation");
  util.textContent = sample ? percent(sample.utilisation) : dash;
  util.className = "value " + (sample && sample.utilisation !== null ?
    (sample.utilisation >= 1 ? "alarm" : sample.utilisation >= limits.warn_utilisation ?
      "warn" : "") : "");
  const ttl = $("time-to-lift-off");
  ttl.textContent = !sample ? dash : sample.beyond_horizon ? "> " +
    limits.forecast_horizon.toFixed(1) + " s" : sample.time_to_lift_off === null ? dash :
    sample.time_to_lift_off.toFixed(1) + " s";
  ttl.className = "value " + (sample && !sample.beyond_horizon &&
    sample.time_to_lift_off !== null ? "alarm" : "");
  $("stamp").textContent = sample ? "t = " + sample.stamp.toFixed(3) + " s" : dash;
  document.body.dataset.stamp = sample ? sample.stamp_key : "";
  $("machine").textContent = latest ? latest.machine_id : dash;
}

function showWeighing(state) {
  const staleAfter = state ? state.stale_after : DEFAULT_STALE;
  const payload = state && fresh(state.payload, staleAfter) ? state.payload : null;
  const totals = state && state.totals ? state.totals : null;
  // net of the tare that logbook_node's weighing holds (none without it)
  const tare = totals && totals.tare !== null ? totals.tare : 0;
  $("payload").textContent = payload && payload.kg !== null ? kg(payload.kg - tare) : dash;
  document.body.dataset.payloadStamp = payload ? String(payload.stamp) : "";
  $("payload").dataset.value = payload && payload.kg !== null ? String(payload.kg) : "";
  $("last-cycle").textContent = totals ? kg(totals.last_cycle) : dash;
  $("shift-total").textContent = totals ? kg(totals.shift_total) + " \u00b7 " +
    (totals.shift_cycles === null ? 0 : totals.shift_cycles) + " cycles" : dash;
}

render();
setInterval(poll, POLL_MS);
setInterval(render, RENDER_MS);
