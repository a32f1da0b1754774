# A campaign as a Kubernetes Indexed Job: N pods, pod I runs shard I of N (hil reads
# JOB_COMPLETION_INDEX), each writes its own folder on a shared volume; then, anywhere:
#   hil sweep merge results/shard-0 ... results/shard-7 --out results/merged
# The image is deploy/build-hil-image.sh's (push it to your registry and set `image`).
apiVersion: batch/v1
kind: Job
metadata:
  name: hil-sweep-random-encounters
spec:
  completions: 8
  parallelism: 8
  completionMode: Indexed
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      securityContext:
        runAsUser: 65532
        fsGroup: 65532
      containers:
        - name: hil
          image: swarm-hil/hil:dev
          # `{shard}` in --out becomes this pod's index. --resume: a pod that is restarted
          # continues its folder instead of starting again.
          args: ["sweep", "random-encounters", "--shards", "8", "--resume",
                 "--out", "/results/shard-{shard}"]
          resources:
            requests: { cpu: "2", memory: "2Gi" }
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: hil-sweep-results
