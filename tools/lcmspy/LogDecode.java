/*
 * LogDecode.java - every event of a run's LCM log decoded in Java by the
 * classes lcm-spy would use: the types lcm-gen makes from msgs/gadpp.lcm,
 * found the way lcm-spy finds them (lcm.spy.LCMTypeDatabase: each class on
 * the class path by its fingerprint, the first 8 bytes of a message).
 *
 *   java -cp /usr/share/java/lcm.jar:build/java/gadpp-lcm.jar LogDecode LOG
 *
 * Prints one line per channel (events, decoded, type) and a total; exit
 * status 0 when every event on a GADPP_* channel decoded, 1 when one did
 * not (no type has its fingerprint, or its decoder refused it), 2 when the
 * log cannot be read. Headless: no window, no network.
 */
import java.io.EOFException;
import java.io.IOException;
import java.lang.reflect.Constructor;
import java.util.Map;
import java.util.TreeMap;

import lcm.logging.Log;
import lcm.spy.LCMTypeDatabase;

public class LogDecode {
    private static final class Count {
        long events, decoded;
        String type = "-";
    }

    public static void main(String[] args) {
        if (args.length != 1) {
            System.err.println("usage: LogDecode LOG");
            System.exit(2);
        }
        LCMTypeDatabase db = new LCMTypeDatabase();
        Map<String, Count> per = new TreeMap<>();
        long total = 0, decoded = 0, gadppFailed = 0;
        Log log;
        try {
            log = new Log(args[0], "r");
        } catch (IOException e) {
            System.err.println("LogDecode: " + args[0] + ": " + e.getMessage());
            System.exit(2);
            return;
        }
        while (true) {
            Log.Event ev;
            try {
                ev = log.readNext();
            } catch (EOFException e) {
                break;
            } catch (IOException e) {
                System.err.println("LogDecode: " + args[0] + ": " + e.getMessage());
                break;
            }
            Count c = per.computeIfAbsent(ev.channel, k -> new Count());
            c.events++;
            total++;
            boolean ok = false;
            if (ev.data.length >= 8) {
                long fp = 0;
                for (int i = 0; i < 8; i++)
                    fp = (fp << 8) | (ev.data[i] & 0xff);
                Class<?> cls = db.getClassByFingerprint(fp);
                if (cls != null) {
                    try {
                        Constructor<?> make = cls.getConstructor(byte[].class);
                        make.newInstance((Object) ev.data);
                        ok = true;
                        c.type = cls.getName();
                    } catch (ReflectiveOperationException e) {
                        ok = false;
                    }
                }
            }
            if (ok) {
                c.decoded++;
                decoded++;
            } else if (ev.channel.startsWith("GADPP_")) {
                gadppFailed++;
            }
        }
        for (Map.Entry<String, Count> e : per.entrySet())
            System.out.println("LogDecode: " + e.getKey() + ": " + e.getValue().events + " events, " +
                               e.getValue().decoded + " decoded as " + e.getValue().type);
        System.out.println("LogDecode: " + total + " events, " + decoded + " decoded, " +
                           gadppFailed + " GADPP event(s) not decoded");
        System.exit(gadppFailed == 0 && total > 0 ? 0 : 1);
    }
}
