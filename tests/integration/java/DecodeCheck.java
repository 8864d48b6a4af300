// Decodes every message on every channel for a while with the project's types jar, the way lcm-spy
// does (by the type fingerprint at the start of each message), and prints one line per channel:
//   decoded <CHANNEL> <type> <count>     or     undecodable <CHANNEL> <reason> <count>
// Usage: java -cp lcm.jar:tg_types.jar:. DecodeCheck <lcm-url> <seconds> <tg_types.jar>
import java.io.DataInput;
import java.util.HashMap;
import java.util.Map;
import java.util.TreeMap;
import java.util.jar.JarEntry;
import java.util.jar.JarFile;
import lcm.lcm.LCM;
import lcm.lcm.LCMDataInputStream;
import lcm.lcm.LCMSubscriber;

public class DecodeCheck implements LCMSubscriber {
  private final Map<Long, Class<?>> byFingerprint = new HashMap<>();
  private final Map<String, String> result = new TreeMap<>();
  private final Map<String, Integer> count = new TreeMap<>();

  DecodeCheck(String jarPath) throws Exception {
    try (JarFile jar = new JarFile(jarPath)) {
      for (JarEntry e : java.util.Collections.list(jar.entries())) {
        if (!e.getName().endsWith(".class")) continue;
        Class<?> c = Class.forName(e.getName().replace('/', '.').replace(".class", ""));
        try {
          byFingerprint.put(c.getField("LCM_FINGERPRINT").getLong(null), c);
        } catch (NoSuchFieldException ignored) {
          // not an LCM type
        }
      }
    }
  }

  @Override
  public synchronized void messageReceived(LCM lcm, String channel, LCMDataInputStream ins) {
    count.merge(channel, 1, Integer::sum);
    try {
      long fingerprint = ins.readLong();
      ins.reset();
      Class<?> type = byFingerprint.get(fingerprint);
      if (type == null) {
        result.put(channel, "undecodable unknown-fingerprint");
        return;
      }
      type.getConstructor(DataInput.class).newInstance(ins);
      result.putIfAbsent(channel, "decoded " + type.getName());
    } catch (Exception ex) {
      result.put(channel, "undecodable " + ex.getClass().getSimpleName());
    }
  }

  public static void main(String[] args) throws Exception {
    DecodeCheck check = new DecodeCheck(args[2]);
    LCM lcm = new LCM(args[0]);
    lcm.subscribe(".*", check);
    Thread.sleep((long) (Double.parseDouble(args[1]) * 1000));
    lcm.close();
    synchronized (check) {
      for (Map.Entry<String, String> e : check.result.entrySet()) {
        String[] r = e.getValue().split(" ", 2);
        System.out.println(r[0] + " " + e.getKey() + " " + r[1] + " " + check.count.get(e.getKey()));
      }
    }
    System.exit(0);
  }
}
