# test_flamenco.sh: farm/flamenco/eawdenoise.js compiled the way Flamenco Manager runs a job
# compiler (in node, with stand-ins for Flamenco's author.*, frameChunker and job objects), and
# each task's `exec` command run here: every frame of the job done, byte-identical to denoising
# it alone, and a chunk reaching past the last frame passes over the frames that do not exist.
. "$ROOT/tests/lib.sh"
. "$ROOT/tests/frames/seqlib.sh"
need node
N=7
mkseq shot $N || { echo "cannot make the input frames"; exit 1; }
refs shot $N ref || { echo "cannot denoise single frames"; exit 1; }
mkdir den

cat >compile.js <<'JS'
// Stand-ins for the Flamenco Manager's job-compiler API (v3): author.Task, author.Command,
// frameChunker (a frame list cut into chunks of consecutive frames "a-b" or single "a").
const fs = require("fs"), vm = require("vm");
const [script, exe, frames, chunk] = process.argv.slice(2);
function expand(spec) {
    const out = [];
    for (const part of spec.split(",")) {
        const m = part.trim().match(/^(\d+)(?:-(\d+))?$/);
        if (!m) throw "bad frames " + part;
        for (let f = +m[1]; f <= +(m[2] || m[1]); f++) out.push(f);
    }
    return out;
}
function frameChunker(spec, size) {
    const fr = expand(spec), chunks = [];
    for (let i = 0; i < fr.length; i += size) {
        const c = fr.slice(i, i + size);
        let s = [], a = c[0], b = c[0];
        for (const f of c.slice(1).concat([null])) {
            if (f === b + 1) { b = f; continue; }
            s.push(a === b ? `${a}` : `${a}-${b}`);
            a = b = f;
        }
        chunks.push(s.join(","));
    }
    return chunks;
}
const tasks = [];
const author = {
    Task: (name, type) => { const t = { name, type, commands: [], addCommand(c) { this.commands.push(c); } }; return t; },
    Command: (name, params) => ({ name, params }),
};
const ctx = { author, frameChunker, print: console.log };
vm.createContext(ctx);
vm.runInContext(fs.readFileSync(script, "utf8"), ctx);
const jt = vm.runInContext("JOB_TYPE", ctx);
const settings = {};
for (const s of jt.settings) if ("default" in s) settings[s.key] = s.default;
Object.assign(settings, { exe, input: "shot/in_####.exr", output: "den/in_####.exr", frames,
                          chunk_size: +chunk, threads: 1 });
for (const s of jt.settings) if (s.required && !(s.key in settings)) throw "required " + s.key;
const job = { settings, addTask: (t) => tasks.push(t) };
ctx.job = job;
vm.runInContext("compileJob(job)", ctx);
for (const t of tasks) {
    if (t.type !== "eawdenoise" || t.commands.length !== 1 || t.commands[0].name !== "exec")
        throw "unexpected task " + JSON.stringify(t);
    console.log(JSON.stringify([t.name, t.commands[0].params.exe].concat(t.commands[0].params.args)));
}
JS

# frames 1-9 in chunks of 3 over a 7-frame shot: 1-3, 4-6, 7-9 (8 and 9 were never rendered).
node compile.js "$ROOT/farm/flamenco/eawdenoise.js" "$EAWDENOISE" 1-9 3 >tasks.txt ||
    { fail "the job compiler failed: $(cat tasks.txt)"; finish; }
cat tasks.txt
[ "$(wc -l <tasks.txt)" -eq 3 ] || fail "wanted 3 tasks"
grep -q '^\["denoise-4-6",.*"--frames","4-6","--skip-existing","--missing","skip","-j","1"\]$' tasks.txt ||
    fail "task 4-6 is not the command expected"
# Run each task's exec as a Worker would: exe with args, no shell.
while read -r line; do
    $PY -c 'import json, subprocess, sys
t = json.loads(sys.argv[1])
sys.exit(subprocess.run(t[1:]).returncode)' "$line" || fail "task failed: $line"
done <tasks.txt
same_as_refs den/in_ ref $(seq 1 $N)
# A requeued task redoes nothing that is done.
line=$(sed -n 2p tasks.txt)
out=$($PY -c 'import json, subprocess, sys
t = json.loads(sys.argv[1])
sys.exit(subprocess.run(t[1:]).returncode)' "$line" 2>&1) || fail "requeued task failed"
case $out in *"3 frames: 0 done, 3 skipped (existing)"*) ;; *) fail "requeue did work again: $out" ;; esac
finish
