// Workgroup exclusive prefix sum (Hillis-Steele over WG lanes). Included by compact.wgsl; mirrored by src/cpu/compact.rs (which computes the same sums sequentially).

var<workgroup> scan_lanes: array<u32, WG>;

// Returns the exclusive prefix of `value` over the workgroup; `total` receives the sum.
// Every invocation of the workgroup must call it (it contains barriers).
fn workgroup_exclusive_scan(lane: u32, value: u32, total: ptr<function, u32>) -> u32 {
    scan_lanes[lane] = value;
    workgroupBarrier();
    for (var offset = 1u; offset < WG; offset = offset << 1u) {
        var add = 0u;
        if (lane >= offset) {
            add = scan_lanes[lane - offset];
        }
        workgroupBarrier();
        scan_lanes[lane] = scan_lanes[lane] + add;
        workgroupBarrier();
    }
    let inclusive = scan_lanes[lane];
    *total = scan_lanes[WG - 1u];
    workgroupBarrier();
    return inclusive - value;
}
