// eawdenoise.js: a Flamenco v3 custom job type: denoise an EXR frame sequence with eawdenoise,
// one task per chunk of frames, each task one `exec` of `eawdenoise --frames CHUNK`.
//
// Install: copy this file into the `scripts/` directory next to the flamenco-manager executable
// and restart the Manager; the job type "eawdenoise" then shows up. Workers that have eawdenoise
// must list the task type in flamenco-worker.yaml, e.g. task_types: [blender, ffmpeg,
// file-management, misc, eawdenoise]. The paths are as the Workers see them (use Flamenco's
// two-way variables, e.g. {jobs}, for mixed platforms).
//
// A task runs `eawdenoise INPUT -o OUTPUT --frames CHUNK --skip-existing --missing skip ...`:
// a requeued task skips the frames its first attempt finished (outputs are atomic), and a chunk
// that reaches past the end of the shot does not fail on frames that were never rendered
// (frames missing inside the shot still fail with --missing error; choose it below).

const JOB_TYPE = {
    label: "EAW Denoise (eawdenoise)",
    description: "Edge-avoiding a-trous denoising of an OpenEXR frame sequence",
    settings: [
        { key: "exe", type: "string", default: "eawdenoise", description: "eawdenoise on the Workers" },
        { key: "input", type: "string", subtype: "hashed_file_path", required: true,
          description: "Noisy frames, with #### for the frame number (one # per digit), e.g. /shots/sh010/render/f_####.exr" },
        { key: "output", type: "string", subtype: "hashed_file_path", required: true,
          description: "Denoised frames, e.g. /shots/sh010/denoised/f_####.exr (the directory must exist)" },
        { key: "frames", type: "string", required: true,
          description: "Frames to denoise: '1-240', '1-240x2', '1,3,5-9'" },
        { key: "chunk_size", type: "int32", default: 10, description: "Frames per task" },
        { key: "missing", type: "string", choices: ["skip", "error"], default: "skip",
          description: "An input frame that does not exist: 'skip' passes over it, 'error' fails the task" },
        { key: "threads", type: "int32", default: 0, description: "Threads per task (0 = all cores of the Worker)" },
        { key: "extra_args", type: "string", default: "",
          description: "More eawdenoise options, separated by spaces, e.g. '--levels 5 --compression piz'" },
    ],
};

// The command line of one chunk of frames ("1-10" or "3,5,7", as frameChunker writes them).
function eawdenoiseArgs(settings, chunk) {
    const args = [settings.input, "-o", settings.output, "--frames", chunk,
                  "--skip-existing", "--missing", settings.missing || "skip"];
    if (settings.threads > 0) args.push("-j", String(settings.threads));
    const extra = (settings.extra_args || "").trim();
    if (extra) for (const a of extra.split(/\s+/)) args.push(a);
    return args;
}

function compileJob(job) {
    const settings = job.settings;
    if (!(settings.chunk_size > 0)) throw "chunk_size must be at least 1";
    const chunks = frameChunker(settings.frames, settings.chunk_size);
    for (const chunk of chunks) {
        const task = author.Task(`denoise-${chunk}`, "eawdenoise");
        task.addCommand(author.Command("exec", {
            exe: settings.exe || "eawdenoise",
            args: eawdenoiseArgs(settings, chunk),
        }));
        job.addTask(task);
    }
}
