#!/usr/bin/env python3
"""Checks examples/batch/k8s-indexed-job.yaml without a cluster (ctest k8s_indexed_job):

1. it validates against tests/app/k8s_job.schema.json (the batch/v1 Job fields it uses, from the
   Kubernetes API reference), and the schema rejects misspelt or invalid variants of it;
2. the rules the API server adds on top of the schema hold: an Indexed Job has completions, a
   pod failure policy needs restartPolicy Never, every volumeMount names a volume, SHARDS equals
   completions, and the command shards by JOB_COMPLETION_INDEX;
3. the container's command itself, run here once per completion index as Kubernetes would run
   it (with the binary on PATH and the paths pointed at tests/), renders every shard, and
   `zeroset batch merge` of the shards passes and covers every scene.

usage: k8s_job_check.py ZEROSET MANIFEST SCHEMA   (run from the source tree)
"""
import copy
import json
import os
import subprocess
import sys
import tempfile

import jsonschema
import yaml


def validate(job, schema):
    jsonschema.Draft7Validator(schema).validate(job)


def rejected(job, schema):
    try:
        validate(job, schema)
    except jsonschema.ValidationError:
        return True
    return False


def main():
    zeroset, manifest, schema_path = sys.argv[1:4]
    with open(manifest) as f:
        documents = list(yaml.safe_load_all(f))
    assert len(documents) == 1, f"{manifest}: expected one document, found {len(documents)}"
    job = documents[0]
    with open(schema_path) as f:
        schema = json.load(f)
    jsonschema.Draft7Validator.check_schema(schema)

    # 1. The schema, and that it can fail.
    validate(job, schema)
    spec = job["spec"]
    mutations = {
        "misspelt completionMode": lambda j: j["spec"].update(completionMod=j["spec"].pop("completionMode")),
        "completionMode 'indexed'": lambda j: j["spec"].update(completionMode="indexed"),
        "restartPolicy Always": lambda j: j["spec"]["template"]["spec"].update(restartPolicy="Always"),
        "completions as a string": lambda j: j["spec"].update(completions="4"),
        "cpu quantity '2 cores'": lambda j: j["spec"]["template"]["spec"]["containers"][0]["resources"]["requests"].update(cpu="2 cores"),
        "apiVersion batch/v2": lambda j: j.update(apiVersion="batch/v2"),
    }
    for what, mutate in mutations.items():
        broken = copy.deepcopy(job)
        mutate(broken)
        assert rejected(broken, schema), f"the schema accepts a Job with {what}"

    # 2. What the API server checks beyond the schema.
    assert spec["completionMode"] == "Indexed", "not an Indexed Job"
    completions = spec["completions"]
    assert completions >= 1, "an Indexed Job needs completions"
    pod = spec["template"]["spec"]
    if "podFailurePolicy" in spec:
        assert pod["restartPolicy"] == "Never", "podFailurePolicy requires restartPolicy: Never"
    volumes = {v["name"] for v in pod.get("volumes", [])}
    (container,) = pod["containers"]
    for mount in container.get("volumeMounts", []):
        assert mount["name"] in volumes, f"volumeMount {mount['name']} names no volume"
    env = {e["name"]: e["value"] for e in container["env"]}
    assert env["SHARDS"] == str(completions), f"SHARDS={env['SHARDS']} but completions={completions}"
    script = container["args"][0]
    assert container["command"] == ["/bin/sh", "-c"], container["command"]
    assert "JOB_COMPLETION_INDEX" in script and "--shard" in script, script

    # 3. The command, run as each pod would run it.
    with tempfile.TemporaryDirectory(prefix="zeroset-k8s-") as out:
        run_env = dict(os.environ)
        run_env.update(env)
        run_env.update(SCENES="tests/scenes", REFERENCES="tests/references", OUT=out, THREADS="1")
        run_env["PATH"] = os.path.dirname(os.path.abspath(zeroset)) + os.pathsep + run_env["PATH"]
        for index in range(completions):
            run_env["JOB_COMPLETION_INDEX"] = str(index)
            done = subprocess.run(["/bin/sh", "-c", script], env=run_env, capture_output=True, text=True)
            assert done.returncode == 0, f"pod {index} exited {done.returncode}:\n{done.stderr}"
        shards = [os.path.join(out, f"shard-{i}") for i in range(completions)]
        merged = os.path.join(out, "merged")
        done = subprocess.run([zeroset, "batch", "merge", *shards, "-o", merged], capture_output=True, text=True)
        assert done.returncode == 0, f"merge exited {done.returncode}:\n{done.stderr}"
        with open(os.path.join(merged, "results.json")) as f:
            results = json.load(f)
        passed = results["counts"]["pass"] + results["counts"]["warn"]  # warn passes (exit code 0)
        assert passed == results["total_scenes"] == len(results["scenes"]) >= 20, results["counts"]
    print(f"k8s-indexed-job: valid batch/v1 Job; {completions} indexed pods rendered "
          f"{results['total_scenes']} scenes, merged, all pass")


if __name__ == "__main__":
    try:
        main()
    except (AssertionError, jsonschema.ValidationError) as e:
        print(f"k8s_job_check: {e}", file=sys.stderr)
        sys.exit(1)
